/* lexer.h: tokens of an equation (prefix lx_), internal to the parser: XMILE's, or Vensim's
 * (.mdl) when the state says so.
 *
 * The lexer turns equation text into tokens with byte offsets and nothing else: it records no
 * diagnostics (a bad token carries an error code and the parser words the message) and it
 * allocates nothing. It also owns the spelling rules of names, shared with ps_canonical.
 */
#ifndef SIMPLE_LEXER_H
#define SIMPLE_LEXER_H

#include <stddef.h>

typedef enum {
    LX_EOF,     /* end of the text */
    LX_ERROR,   /* a token that cannot be read; err says why */
    LX_NUM,     /* number literal: num */
    LX_NAME,    /* name: one or more words or quoted parts; [start, end) is the whole span */
    LX_IF, LX_THEN, LX_ELSE, LX_AND, LX_OR, LX_NOT, LX_MOD, /* keywords, any case */
    LX_PLUS, LX_MINUS, LX_STAR, LX_SLASH, LX_CARET,
    LX_LPAREN, LX_RPAREN, LX_LBRACKET, LX_RBRACKET,
    LX_COMMA, LX_COLON, LX_APOS, LX_AT,
    LX_LT, LX_LE, LX_GT, LX_GE, LX_EQ, LX_NE, /* LX_EQ is = or ==, LX_NE is <> or != */
    LX_BANG,    /* Vensim: '!' after a subscript, "every element of" */
    LX_STRING,  /* Vensim: 'text', the file and cell arguments of the GET functions */
} lx_type;

typedef enum {
    LX_OK,        /* a good token */
    LX_EBADNUM,   /* LX_NUM whose text is not a number (value 0); reading can go on */
    LX_ECOMMENT,  /* LX_ERROR: '{' without '}' */
    LX_EQUOTE,    /* LX_ERROR: '"' without its closing '"' */
    LX_ECHAR,     /* LX_ERROR: a byte that starts no token */
} lx_err;

typedef struct {
    lx_type type; /* what was read */
    lx_err err;   /* LX_OK unless the token is bad */
    int start;    /* byte offset of the first character (of the bad spot for LX_ERROR) */
    int end;      /* byte offset just past the token */
    double num;   /* LX_NUM: the value */
} lx_token;

typedef struct {
    const char *text; /* NUL-terminated equation text */
    int pos;          /* offset of the next unread byte */
    int vensim;       /* Vensim's syntax: no keywords among the words (IF THEN ELSE is a
                         function's name), :AND: :OR: :NOT: :NA:, '!' and 'strings' */
} lx_state;

/* NA, Vensim's "not available" value (:NA:): a number, not NaN, so that a model may test it. */
#define LX_VENSIM_NA (-1.298074214633707e33)

void lx_init(lx_state *ls, const char *text, int vensim);
/* Reads the next token into t, skipping blanks, {comments} and backslash-newline. After
 * LX_EOF or LX_ERROR it keeps returning LX_EOF. */
void lx_next(lx_state *ls, lx_token *t);

/* Spells the name written as s[0..n) into out (at most cap bytes with the terminator; cap 0
 * writes nothing) and returns the full length. canonical = 1: the form of ps_canonical;
 * canonical = 0: the display form, quotes dropped, \" and \\ resolved, blanks between words
 * made one space. Neither form is ever longer than n. */
size_t lx_name(const char *s, size_t n, char *out, size_t cap, int canonical);

#endif
