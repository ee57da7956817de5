/* lexer.c: equation text to tokens (see lexer.h).
 *
 * Names are the delicate part. A variable whose name has spaces appears unquoted in equations
 * ("Teacup Temperature - Room Temperature"), so consecutive words join into one name unless a
 * word is a keyword. Numbers are checked strictly, so that "1e" or "1.2.3" is one bad number
 * instead of a number followed by a name.
 */
#include "lexer.h"

#include <locale.h>
#include <stdlib.h>
#include <string.h>

static int is_digit(int c) { return c >= '0' && c <= '9'; }
static int is_alpha(int c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
/* Bytes from 0x80 up are pieces of UTF-8 sequences; names may hold any of them. */
static int is_word_start(int c) { return is_alpha(c) || c == '_' || c >= 0x80; }
static int is_word_char(int c)
{
    return is_word_start(c) || is_digit(c) || c == '$' || c == '.';
}
/* Vensim's names may also hold ' & and % after their first character, and no '.'. */
static int is_vensim_word_char(int c)
{
    return is_word_start(c) || is_digit(c) || c == '$' || c == '\'' || c == '&' || c == '%';
}
static int is_blank(int c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

/* Length of the line break (LF, CRLF or a lone CR) at s, of at most rem bytes; 0 if none. */
static int line_break(const char *s, size_t rem)
{
    if (rem >= 1 && s[0] == '\n')
        return 1;
    if (rem >= 1 && s[0] == '\r')
        return (rem >= 2 && s[1] == '\n') ? 2 : 1;
    return 0;
}

/* Skips blanks and backslash-newline continuations: what may separate the words of a name. */
static int skip_blanks(const char *t, int i)
{
    for (;;) {
        int k;
        if (is_blank((unsigned char)t[i]))
            i++;
        else if (t[i] == '\\' && (k = line_break(t + i + 1, 2)) > 0)
            i += 1 + k;
        else
            return i;
    }
}

static int word_end(const char *t, int i)
{
    while (is_word_char((unsigned char)t[i]))
        i++;
    return i;
}

static int vensim_word_end(const char *t, int i)
{
    while (is_vensim_word_char((unsigned char)t[i]))
        i++;
    return i;
}

static const struct {
    const char *word; /* lower case */
    lx_type type;     /* its token */
} keywords[] = {
    {"if", LX_IF},   {"then", LX_THEN}, {"else", LX_ELSE}, {"and", LX_AND},
    {"or", LX_OR},   {"not", LX_NOT},   {"mod", LX_MOD},
};

/* The keyword spelt by the n bytes at s in any case, or LX_NAME. Compared in ASCII by hand
 * so that the locale cannot change what a keyword is. */
static lx_type keyword(const char *s, int n)
{
    if (n < 2 || n > 4)
        return LX_NAME;
    for (size_t k = 0; k < sizeof keywords / sizeof keywords[0]; k++) {
        const char *w = keywords[k].word;
        int i = 0;
        while (i < n && w[i] && (s[i] | 0x20) == w[i])
            i++;
        if (i == n && w[i] == '\0')
            return keywords[k].type;
    }
    return LX_NAME;
}

/* Reads a name beginning at i (a word or a quoted part). Parts joined by '.' ("Module A".x)
 * and unquoted words separated by blanks make one name. Returns the end of the name; *badq
 * becomes the offset of an unterminated quote, if any. */
static int scan_name(const char *t, int i, int *badq)
{
    for (;;) {
        if (t[i] == '"') {
            int q = i++;
            while (t[i] && t[i] != '"')
                i += (t[i] == '\\' && t[i + 1]) ? 2 : 1;
            if (!t[i]) {
                *badq = q;
                return i;
            }
            i++;
            if (t[i] == '.' && (is_word_start((unsigned char)t[i + 1]) || t[i + 1] == '"')) {
                i++;
                continue;
            }
            return i;
        }
        i = word_end(t, i);
        if (t[i] == '"' && t[i - 1] == '.')
            continue;
        /* A following word starting with a digit joins too: Vensim-style names such as
         * "Stock 1" are common, and a name followed by a number is never valid otherwise. */
        int j = skip_blanks(t, i);
        unsigned char c = (unsigned char)t[j];
        if (j == i || !(is_word_start(c) || is_digit(c)))
            return i;
        if (keyword(t + j, word_end(t, j) - j) != LX_NAME)
            return i;
        i = j;
    }
}

/* A Vensim name: a quoted part, or unquoted words joined by blanks; there are no keywords, so
 * every following word joins (IF THEN ELSE is one name, a function's). */
static int scan_vensim_name(const char *t, int i, int *badq)
{
    if (t[i] == '"') {
        int q = i++;
        while (t[i] && t[i] != '"')
            i += (t[i] == '\\' && t[i + 1]) ? 2 : 1;
        if (!t[i]) {
            *badq = q;
            return i;
        }
        return i + 1;
    }
    for (;;) {
        i = vensim_word_end(t, i);
        int j = skip_blanks(t, i);
        unsigned char c = (unsigned char)t[j];
        if (j == i || !(is_word_start(c) || is_digit(c)))
            return i;
        i = j;
    }
}

/* The Vensim operator spelt :WORD: at s (:AND:, :OR:, :NOT:, :NA:), its length in *len; LX_ERROR
 * when s holds none of them. */
static lx_type vensim_colon_word(const char *s, int *len)
{
    static const struct {
        const char *word; /* upper case, colons included */
        lx_type type;     /* its token */
    } ops[] = {{":AND:", LX_AND}, {":OR:", LX_OR}, {":NOT:", LX_NOT}, {":NA:", LX_NUM}};
    for (size_t k = 0; k < sizeof ops / sizeof ops[0]; k++) {
        const char *w = ops[k].word;
        int i = 0;
        while (w[i] && s[i] && (s[i] & ~0x20) == (w[i] & ~0x20))
            i++;
        if (!w[i]) {
            *len = i;
            return ops[k].type;
        }
    }
    return LX_ERROR;
}

/* The value of the well-formed number at s (n bytes). strtod reads exactly our number syntax
 * but follows the locale's decimal point; under a locale whose point is not '.', a copy with
 * the point replaced is read instead. */
static double to_double(const char *s, int n)
{
    char *end;
    double v = strtod(s, &end);
    if (end == s + n)
        return v;
    char buf[512];
    if (n >= (int)sizeof buf)
        return v;
    memcpy(buf, s, (size_t)n);
    buf[n] = '\0';
    char *dot = strchr(buf, '.');
    if (dot)
        *dot = localeconv()->decimal_point[0];
    return strtod(buf, NULL);
}

/* Reads the number at i into t: digits [. digits] [e [+-] digits], or . digits [...]. Any
 * name character right after it makes the whole run one bad number. */
static int scan_number(const char *s, int i, lx_token *t)
{
    int start = i;
    while (is_digit(s[i]))
        i++;
    if (s[i] == '.') {
        i++;
        while (is_digit(s[i]))
            i++;
    }
    if (s[i] == 'e' || s[i] == 'E') {
        int k = i + 1;
        if (s[k] == '+' || s[k] == '-')
            k++;
        if (is_digit(s[k])) {
            i = k;
            while (is_digit(s[i]))
                i++;
        }
    }
    t->type = LX_NUM;
    if (is_word_char((unsigned char)s[i])) {
        t->err = LX_EBADNUM;
        return word_end(s, i);
    }
    t->num = to_double(s + start, i - start);
    return i;
}

void lx_init(lx_state *ls, const char *text, int vensim)
{
    ls->text = text;
    ls->pos = 0;
    ls->vensim = vensim;
}

/* Ends the token stream at a bad spot: the error token, then LX_EOF for ever. */
static void fail(lx_state *ls, lx_token *t, int at, lx_err err)
{
    t->type = LX_ERROR;
    t->err = err;
    t->start = at;
    t->end = at + 1;
    ls->pos = at + (int)strlen(ls->text + at);
}

void lx_next(lx_state *ls, lx_token *t)
{
    const char *s = ls->text;
    int i = ls->pos;
    t->err = LX_OK;
    t->num = 0;
    for (;;) {
        i = skip_blanks(s, i);
        if (s[i] != '{')
            break;
        int open = i;
        while (s[i] && s[i] != '}')
            i++;
        if (!s[i]) {
            fail(ls, t, open, LX_ECOMMENT);
            return;
        }
        i++;
    }
    t->start = i;
    unsigned char c = (unsigned char)s[i];
    int n = 1; /* length of an operator */
    switch (c) {
    case '\0': t->type = LX_EOF; n = 0; break;
    case '+': t->type = LX_PLUS; break;
    case '-': t->type = LX_MINUS; break;
    case '*': t->type = LX_STAR; break;
    case '/': t->type = LX_SLASH; break;
    case '^': t->type = LX_CARET; break;
    case '(': t->type = LX_LPAREN; break;
    case ')': t->type = LX_RPAREN; break;
    case '[': t->type = LX_LBRACKET; break;
    case ']': t->type = LX_RBRACKET; break;
    case ',': t->type = LX_COMMA; break;
    case ':':
        t->type = LX_COLON;
        if (ls->vensim) {
            int len = 0;
            lx_type k = vensim_colon_word(s + i, &len);
            if (k != LX_ERROR) {
                t->type = k;
                if (k == LX_NUM)
                    t->num = LX_VENSIM_NA;
                n = len;
            }
        }
        break;
    case '\'':
        t->type = LX_APOS;
        if (ls->vensim) { /* 'text': up to the next quote on the line */
            int e = i + 1;
            while (s[e] && s[e] != '\'' && s[e] != '\n' && s[e] != '\r')
                e++;
            if (s[e] != '\'') {
                fail(ls, t, i, LX_EQUOTE);
                return;
            }
            t->type = LX_STRING;
            n = e + 1 - i;
        }
        break;
    case '@': t->type = LX_AT; break;
    case '<':
        if (s[i + 1] == '=')
            t->type = LX_LE, n = 2;
        else if (s[i + 1] == '>')
            t->type = LX_NE, n = 2;
        else
            t->type = LX_LT;
        break;
    case '>':
        if (s[i + 1] == '=')
            t->type = LX_GE, n = 2;
        else
            t->type = LX_GT;
        break;
    case '=':
        t->type = LX_EQ;
        n = s[i + 1] == '=' ? 2 : 1;
        break;
    case '!':
        if (ls->vensim) {
            t->type = LX_BANG;
            break;
        }
        if (s[i + 1] != '=') {
            fail(ls, t, i, LX_ECHAR);
            return;
        }
        t->type = LX_NE;
        n = 2;
        break;
    default:
        if (is_digit(c) || (c == '.' && is_digit(s[i + 1]))) {
            ls->pos = t->end = scan_number(s, i, t);
            return;
        }
        if (ls->vensim && (c == '"' || is_word_start(c))) {
            int badq = -1;
            int e = scan_vensim_name(s, i, &badq);
            if (badq >= 0) {
                fail(ls, t, badq, LX_EQUOTE);
                return;
            }
            t->type = LX_NAME;
            ls->pos = t->end = e;
            return;
        }
        if (c == '"' || is_word_start(c)) {
            if (c != '"') {
                int e = word_end(s, i);
                lx_type k = keyword(s + i, e - i);
                if (k != LX_NAME) {
                    t->type = k;
                    ls->pos = t->end = e;
                    return;
                }
            }
            int badq = -1;
            int e = scan_name(s, i, &badq);
            if (badq >= 0) {
                fail(ls, t, badq, LX_EQUOTE);
                return;
            }
            t->type = LX_NAME;
            ls->pos = t->end = e;
            return;
        }
        fail(ls, t, i, LX_ECHAR);
        return;
    }
    ls->pos = t->end = i + n;
}

size_t lx_name(const char *s, size_t n, char *out, size_t cap, int canonical)
{
    size_t len = 0;  /* length of the result so far, written or not */
    int pending = 0; /* a run of blanks waits to become one separator */
    int quoted = 0;  /* inside "..." */
    char sep = canonical ? '_' : ' ';
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c == '"') {
            quoted = !quoted;
            continue;
        }
        if (c == '\\' && i + 1 < n) {
            unsigned char d = (unsigned char)s[i + 1];
            int k;
            if (d == '"' || d == '\\') {
                c = d;
                i++;
            } else if (d == 'n' && canonical) {
                pending = 1;
                i++;
                continue;
            } else if ((k = line_break(s + i + 1, n - i - 1)) > 0) {
                pending = 1;
                i += (size_t)k;
                continue;
            }
        } else if (is_blank(c) || (c == '_' && canonical)) {
            /* the display form keeps a quoted name's own blanks as written */
            if (canonical || !quoted) {
                pending = 1;
                continue;
            }
        } else if (canonical && c >= 'A' && c <= 'Z') {
            c = (unsigned char)(c + ('a' - 'A'));
        }
        if (pending && len > 0) {
            if (len + 1 < cap)
                out[len] = sep;
            len++;
        }
        pending = 0;
        if (len + 1 < cap)
            out[len] = (char)c;
        len++;
    }
    if (cap > 0)
        out[len < cap ? len : cap - 1] = '\0';
    return len;
}
