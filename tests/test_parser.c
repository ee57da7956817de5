/* test_parser.c: the equation lexer and parser (engine/lexer.c, engine/parser.c).
 *
 * Trees are checked by printing them fully parenthesised or by evaluating their numbers with
 * the small printer and evaluator below; errors by their exact text, position included.
 * A fuzz test feeds random bytes and random token soup and asks only for no crash and for
 * "NULL if and only if an error was recorded".
 */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "diag.h"
#include "parser.h"

typedef struct {
    ar_arena a;     /* trees of the current test */
    sd_diags *d;    /* its diagnostics */
    char buf[4096]; /* printed tree */
} fx;

static int setup(void **state)
{
    fx *f = calloc(1, sizeof *f);
    if (!f)
        return -1;
    ar_init(&f->a);
    f->d = sd_diags_new();
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    fx *f = *state;
    ar_free(&f->a);
    sd_diags_free(f->d);
    free(f);
    return 0;
}

static const ps_source src_model = {"m.xmile", 10, 5, "x", NULL, 0, 0};

/* ---- printer and evaluator ---- */

static const char *op_text(ps_op op)
{
    static const char *const names[] = {
        [PS_ADD] = "+",  [PS_SUB] = "-",  [PS_MUL] = "*",   [PS_DIV] = "/",  [PS_MOD] = "MOD",
        [PS_POW] = "^",  [PS_LT] = "<",   [PS_LE] = "<=",   [PS_GT] = ">",   [PS_GE] = ">=",
        [PS_EQ] = "=",   [PS_NE] = "<>",  [PS_AND] = "AND", [PS_OR] = "OR",  [PS_NEG] = "-",
        [PS_PLUS] = "+", [PS_NOT] = "NOT ",
    };
    return names[op];
}

typedef struct {
    char *s;  /* output */
    size_t n; /* used */
    size_t cap;
} sbuf;

static void put(sbuf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    if (b->n < b->cap) {
        int k = vsnprintf(b->s + b->n, b->cap - b->n, fmt, ap);
        b->n += k > 0 ? (size_t)k : 0;
        if (b->n > b->cap)
            b->n = b->cap;
    }
    va_end(ap);
}

static void print_args(sbuf *b, const ps_node *n, const char *open, const char *close);

static void print_node(sbuf *b, const ps_node *n)
{
    if (!n) {
        put(b, "<null>");
        return;
    }
    switch (n->kind) {
    case PS_NUM: put(b, "%g", n->num); break;
    case PS_NAME:
        put(b, "%s", n->name);
        if (n->nargs)
            print_args(b, n, "[", "]");
        break;
    case PS_CALL:
        put(b, "%s", n->name);
        print_args(b, n, "(", ")");
        break;
    case PS_UNARY:
        put(b, "(%s", op_text(n->op));
        print_node(b, n->args[0]);
        put(b, ")");
        break;
    case PS_BINARY:
        put(b, "(");
        print_node(b, n->args[0]);
        put(b, " %s ", op_text(n->op));
        print_node(b, n->args[1]);
        put(b, ")");
        break;
    case PS_IF:
        put(b, "(IF ");
        print_node(b, n->args[0]);
        put(b, " THEN ");
        print_node(b, n->args[1]);
        put(b, " ELSE ");
        print_node(b, n->args[2]);
        put(b, ")");
        break;
    case PS_STAR: put(b, n->name ? "*:%s" : "*", n->name); break;
    case PS_RANGE:
        print_node(b, n->args[0]);
        put(b, ":");
        print_node(b, n->args[1]);
        break;
    case PS_TRANSPOSE:
        print_node(b, n->args[0]);
        put(b, "'");
        break;
    case PS_POSITION: put(b, "@%g", n->num); break;
    }
}

static void print_args(sbuf *b, const ps_node *n, const char *open, const char *close)
{
    put(b, "%s", open);
    for (int i = 0; i < n->nargs; i++) {
        if (i)
            put(b, ",");
        print_node(b, n->args[i]);
    }
    put(b, "%s", close);
}

/* Evaluates a tree of numbers; NAN for anything else. */
static double eval(const ps_node *n)
{
    switch (n->kind) {
    case PS_NUM: return n->num;
    case PS_UNARY: {
        double x = eval(n->args[0]);
        return n->op == PS_NEG ? -x : n->op == PS_PLUS ? x : (double)(x == 0);
    }
    case PS_IF: return eval(n->args[0]) != 0 ? eval(n->args[1]) : eval(n->args[2]);
    case PS_BINARY: {
        double x = eval(n->args[0]), y = eval(n->args[1]);
        switch (n->op) {
        case PS_ADD: return x + y;
        case PS_SUB: return x - y;
        case PS_MUL: return x * y;
        case PS_DIV: return x / y;
        case PS_MOD: return fmod(x, y);
        case PS_POW: return pow(x, y);
        case PS_LT: return x < y;
        case PS_LE: return x <= y;
        case PS_GT: return x > y;
        case PS_GE: return x >= y;
        case PS_EQ: return x == y;
        case PS_NE: return x != y;
        case PS_AND: return x != 0 && y != 0;
        case PS_OR: return x != 0 || y != 0;
        default: return NAN;
        }
    }
    default: return NAN;
    }
}

/* ---- helpers ---- */

static ps_node *parse(fx *f, const char *text) { return ps_parse(text, &src_model, &f->a, f->d); }

/* The tree of text printed fully parenthesised; fails the test on a parse error. */
static const char *tree(fx *f, const char *text)
{
    int before = sd_diags_errors(f->d);
    ps_node *n = parse(f, text);
    if (!n) {
        print_error("parse of \"%s\" failed: %s\n", text,
                    sd_diags_message(f->d, sd_diags_count(f->d) - 1));
        fail();
    }
    assert_int_equal(sd_diags_errors(f->d), before);
    sbuf b = {f->buf, 0, sizeof f->buf};
    f->buf[0] = '\0';
    print_node(&b, n);
    return f->buf;
}

static double value(fx *f, const char *text)
{
    ps_node *n = parse(f, text);
    if (!n) {
        print_error("parse of \"%s\" failed: %s\n", text,
                    sd_diags_message(f->d, sd_diags_count(f->d) - 1));
        fail();
    }
    return eval(n);
}

/* The single error that parsing text records. */
static const char *error_of(fx *f, const char *text, const ps_source *src)
{
    int before = sd_diags_count(f->d);
    ps_node *n = ps_parse(text, src, &f->a, f->d);
    assert_null(n);
    assert_int_equal(sd_diags_count(f->d), before + 1);
    return sd_diags_message(f->d, before);
}

#define assert_tree(text, expected) assert_string_equal(tree(f, (text)), (expected))
#define assert_value(text, expected) assert_close(value(f, (text)), (expected), 1e-12)
#define assert_error(text, expected) \
    assert_string_equal(error_of(f, (text), &src_model), (expected))

/* ---- tests ---- */

static void test_precedence(void **state)
{
    fx *f = *state;
    assert_value("-2^2", -4);
    assert_value("2^3^2", 512);
    assert_value("2^-1", 0.5);
    assert_value("2^-1^2", 0.5); /* 2^(-(1^2)) */
    assert_value("1+2*3", 7);
    assert_value("10-4-3", 3);
    assert_value("100/10/5", 2);
    assert_value("7 MOD 3", 1);
    assert_value("7 mod 3 * 2", 2);   /* (7 mod 3) * 2 */
    assert_value("1 + 7 MOD 3", 2);
    assert_value("2*3^2", 18);
    assert_value("-3*2", -6);
    assert_value("--3", 3);
    assert_value("+-+3", -3);
    assert_value("(1+2)*3", 9);
    assert_value("IF 1 THEN 2 ELSE 3", 2);
    assert_value("IF 0 THEN 2 ELSE 3", 3);
    assert_value("IF 0 THEN 2 ELSE 3 + 4", 7);    /* ELSE reaches to the end */
    assert_value("(IF 0 THEN 2 ELSE 3) + 4", 7);
    assert_value("(IF 1 THEN 2 ELSE 3) + 4", 6);
    assert_value("1 + IF 1 THEN 2 ELSE 3", 3);
    assert_value("IF 0 THEN 1 ELSE IF 1 THEN 2 ELSE 3", 2);
    assert_value("IF IF 1 THEN 0 ELSE 1 THEN 5 ELSE 6", 6);
    assert_value("NOT 0 AND 1", 1);
    assert_value("NOT 1 AND 0", 0);
    assert_value("not 1 or 1", 1);
    assert_value("1 OR 0 AND 0", 1); /* AND binds tighter */
    assert_value("1 + 1 = 2", 1);    /* comparisons below arithmetic */
    assert_value("1 < 2 = 1", 1);    /* (1<2) = 1 */
    assert_value("2 > 1 + 1", 0);
    assert_value("2 >= 1 + 1", 1);
    assert_value("3 <= 2", 0);
    assert_value("1 <> 2", 1);
    assert_value("1 != 1", 0);
    assert_value("1 == 1", 1);
    assert_value("1 < 2 AND 2 < 3", 1);
    assert_value("-2^2 + 10", 6);

    assert_tree("a + b * c - d", "((a + (b * c)) - d)");
    assert_tree("a - b - c", "((a - b) - c)");
    assert_tree("a ^ b ^ c", "(a ^ (b ^ c))");
    assert_tree("-a ^ b", "(-(a ^ b))");
    assert_tree("a ^ -b * c", "((a ^ (-b)) * c)");
    assert_tree("NOT a = b", "((NOT a) = b)");
    assert_tree("a OR b AND c = d < e + f * g ^ h",
                "(a OR (b AND (c = (d < (e + (f * (g ^ h)))))))");
    assert_tree("a AND b OR c", "((a AND b) OR c)");
    assert_tree("a = b <> c", "((a = b) <> c)");
    assert_tree("IF a THEN b ELSE c OR d", "(IF a THEN b ELSE (c OR d))");
    assert_tree("a * IF b THEN c ELSE d + e", "(a * (IF b THEN c ELSE (d + e)))");
}

static void test_numbers(void **state)
{
    fx *f = *state;
    assert_value("12", 12);
    assert_value(".24", 0.24);
    assert_value("1.", 1);
    assert_value("1e-3", 1e-3);
    assert_value("2.4E2", 240);
    assert_value("1E+5", 1e5);
    assert_value("1.5e3", 1500);
    assert_value("1.e2", 100);
    assert_value("0", 0);
    assert_value("007", 7);
    assert_value("  42  \n\n", 42);
    assert_value("42\r\n", 42);
    assert_value("\n\t3.25 \r", 3.25);
    assert_value("1e-400", 0); /* underflow is zero, not an error */
    ps_node *n = parse(f, "12");
    assert_non_null(n);
    assert_int_equal(n->kind, PS_NUM);
    assert_int_equal(n->offset, 0);
}

static void test_bad_numbers(void **state)
{
    fx *f = *state;
    assert_error("1e", "m.xmile:10:5: error: in 'x': bad number '1e'");
    assert_error("1.2.3", "m.xmile:10:5: error: in 'x': bad number '1.2.3'");
    assert_error("2 * 1e+x", "m.xmile:10:9: error: in 'x': bad number '1e'");
    assert_error("1e5x", "m.xmile:10:5: error: in 'x': bad number '1e5x'");
    assert_error("3.a + 1", "m.xmile:10:5: error: in 'x': bad number '3.a'");
    assert_error("1e999", "m.xmile:10:5: error: in 'x': number '1e999' is too large");
    assert_error("2 1e999", "m.xmile:10:7: error: in 'x': number '1e999' is too large");
    assert_error("1 2.2.2", "m.xmile:10:7: error: in 'x': bad number '2.2.2'");
    /* a bad number does not stop the parse: both are reported */
    int before = sd_diags_count(f->d);
    assert_null(parse(f, "1e + 2.2.2"));
    assert_int_equal(sd_diags_count(f->d), before + 2);
    assert_string_equal(sd_diags_message(f->d, before + 1),
                        "m.xmile:10:10: error: in 'x': bad number '2.2.2'");
}

static void test_names(void **state)
{
    fx *f = *state;
    ps_node *n = parse(f, "\"Heat  Loss\"");
    assert_non_null(n);
    assert_int_equal(n->kind, PS_NAME);
    assert_int_equal(n->nargs, 0);
    assert_string_equal(n->name, "heat_loss");
    assert_string_equal(n->raw, "Heat  Loss");
    assert_tree("heat_loss", "heat_loss");
    assert_tree("HEAT LOSS", "heat_loss");
    assert_tree("Heat__ _Loss", "heat_loss");
    n = parse(f, "Teacup Temperature - Room Temperature");
    assert_non_null(n);
    assert_int_equal(n->kind, PS_BINARY);
    assert_string_equal(n->args[0]->name, "teacup_temperature");
    assert_string_equal(n->args[0]->raw, "Teacup Temperature");
    assert_string_equal(n->args[1]->name, "room_temperature");
    assert_int_equal(n->args[1]->offset, 21);
    /* words join across tabs, line breaks and continuations, not across keywords */
    assert_tree("time\tto \r\n fill", "time_to_fill");
    assert_tree("a \\\n b", "a_b");
    n = parse(f, "Time \n  To  Fill * 2");
    assert_non_null(n);
    assert_string_equal(n->args[0]->raw, "Time To Fill");
    assert_tree("IF cold weather THEN heat on ELSE off switch",
                "(IF cold_weather THEN heat_on ELSE off_switch)");
    assert_tree("a and b", "(a AND b)");
    assert_tree("a Mod b", "(a MOD b)");
    /* where an operand is expected, MOD names a variable (tests/lookups_funcnames has one) */
    assert_tree("mod", "mod");
    assert_tree("mod MOD 2", "(mod MOD 2)");
    assert_tree("Stock 1 + 2", "(stock_1 + 2)");
    /* the other name characters */
    assert_tree("a$b_1 + module.var", "(a$b_1 + module.var)");
    assert_tree("_x", "x");
    assert_tree("Größe * 2", "(größe * 2)"); /* UTF-8 bytes; only ASCII is lowered */
    assert_tree("\"Module A\".\"Heat Loss\" + \"Module A\".x + m.\"y z\"",
                "((module_a.heat_loss + module_a.x) + m.y_z)");
    /* quoted names: escapes, keywords, operators inside */
    n = parse(f, "\"say \\\"hi\\\" \\\\ now\"");
    assert_non_null(n);
    assert_string_equal(n->raw, "say \"hi\" \\ now");
    assert_string_equal(n->name, "say_\"hi\"_\\_now");
    n = parse(f, "\"Heat\\nLoss\"");
    assert_non_null(n);
    assert_string_equal(n->name, "heat_loss");
    assert_string_equal(n->raw, "Heat\\nLoss");
    assert_tree("\"IF\" + \"a-b\"", "(if + a-b)");
    assert_error("\"  \" + 1", "m.xmile:10:5: error: in 'x': empty name");
}

static void test_canonical(void **state)
{
    fx *f = *state;
    assert_string_equal(ps_canonical(&f->a, "\"Heat  Loss\""), "heat_loss");
    assert_string_equal(ps_canonical(&f->a, "heat_loss"), "heat_loss");
    assert_string_equal(ps_canonical(&f->a, "HEAT LOSS"), "heat_loss");
    assert_string_equal(ps_canonical(&f->a, "  Heat\\nLoss__"), "heat_loss");
    assert_string_equal(ps_canonical(&f->a, "Heat\r\n\tLoss"), "heat_loss");
    assert_string_equal(ps_canonical(&f->a, "Heat \\n _ Loss"), "heat_loss");
    assert_string_equal(ps_canonical(&f->a, "a\\\"b\\\\c"), "a\"b\\c");
    assert_string_equal(ps_canonical(&f->a, "Cost {USD}"), "cost_{usd}");
    assert_string_equal(ps_canonical(&f->a, ""), "");
    assert_string_equal(ps_canonical(&f->a, "___"), "");
    char out[8];
    assert_string_equal(ps_canonical_buf("Heat Loss", out, sizeof out), "heat_lo");
    assert_string_equal(ps_canonical_buf(" A  B ", out, sizeof out), "a_b");
    assert_string_equal(ps_canonical_buf("xyz", out, 1), "");
    out[0] = 'q';
    ps_canonical_buf("xyz", out, 0); /* writes nothing */
    assert_int_equal(out[0], 'q');
}

static void test_comments_continuations(void **state)
{
    fx *f = *state;
    assert_value("{start} 1 {one} + {plus} 2 {end}", 3);
    assert_value("1 +{no space}2", 3);
    assert_value("{multi\nline} 4", 4);
    assert_value("1 + \\\n 2", 3);
    assert_value("1 + \\\r\n 2", 3);
    assert_value("1 + \\\r 2", 3);
    assert_tree("a {comment} * b", "(a * b)");
    assert_tree("f(a, {skip} b)", "f(a,b)");
    assert_error("1 + {open", "m.xmile:10:9: error: in 'x': unterminated comment");
    assert_error("{only a comment}", "m.xmile:10:5: error: in 'x': empty equation");
    assert_error("", "m.xmile:10:5: error: in 'x': empty equation");
    assert_error("  \n\t \\\n ", "m.xmile:10:5: error: in 'x': empty equation");
}

static void test_calls(void **state)
{
    fx *f = *state;
    ps_node *n = parse(f, "TIME()");
    assert_non_null(n);
    assert_int_equal(n->kind, PS_CALL);
    assert_int_equal(n->nargs, 0);
    assert_string_equal(n->name, "time");
    assert_string_equal(n->raw, "TIME");
    assert_tree("ABS(-x)", "abs((-x))");
    assert_tree("STEP(height, 5, 1 + 2)", "step(height,5,(1 + 2))");
    assert_tree("Smooth Time Lookup (x) * 2", "(smooth_time_lookup(x) * 2)");
    assert_tree("MAX(MIN(a, b), c ^ 2) + 1", "(max(min(a,b),(c ^ 2)) + 1)");
    assert_tree("f(IF a THEN b ELSE c, d)", "f((IF a THEN b ELSE c),d)");
    n = parse(f, "x + sum(a,b,c,d,e,f,g,h,i,j,k,l,m,n,o,p,q,r,s,t)"); /* past 16 */
    assert_non_null(n);
    assert_int_equal(n->args[1]->nargs, 20);
    assert_string_equal(n->args[1]->args[19]->name, "t");
    assert_error("f(a,)", "m.xmile:10:9: error: in 'x': unexpected ')'");
    assert_error("f(a b", "m.xmile:10:10: error: in 'x': expected ')' at end of equation");
    assert_error("f(a; b)", "m.xmile:10:8: error: in 'x': unexpected character ';'");
}

static void test_subscripts(void **state)
{
    fx *f = *state;
    ps_node *n = parse(f, "a[i, j]");
    assert_non_null(n);
    assert_int_equal(n->kind, PS_NAME);
    assert_int_equal(n->nargs, 2);
    assert_string_equal(n->args[1]->name, "j");
    assert_tree("pop[Boston, 2]", "pop[boston,2]");
    assert_tree("SUM(a[*])", "sum(a[*])");
    n = parse(f, "SUM(a[*:Region Name])");
    assert_non_null(n);
    assert_int_equal(n->args[0]->args[0]->kind, PS_STAR);
    assert_string_equal(n->args[0]->args[0]->name, "region_name");
    assert_string_equal(n->args[0]->args[0]->raw, "Region Name");
    assert_tree("a[1:3]", "a[1:3]");
    assert_tree("a[lo:hi, *]", "a[lo:hi,*]");
    assert_tree("a[@2]", "a[@2]");
    assert_tree("a[Dim.elem]", "a[dim.elem]");
    assert_tree("a[i + 1, j - 1]", "a[(i + 1),(j - 1)]");
    assert_tree("a[b[1]]", "a[b[1]]");
    assert_tree("m'", "m'");
    assert_tree("m[*, 1]' * 2", "(m[*,1]' * 2)");
    assert_tree("(a + b)''", "(a + b)''");
    assert_tree("-m'^2", "(-(m' ^ 2))");
    assert_error("a[]", "m.xmile:10:7: error: in 'x': unexpected ']'");
    assert_error("a[1", "m.xmile:10:8: error: in 'x': expected ']' at end of equation");
    assert_error("a[*:]", "m.xmile:10:9: error: in 'x': expected dimension name near ']'");
    assert_error("a[@x]", "m.xmile:10:8: error: in 'x': expected number near 'x'");
    assert_error("a[@1.5]", "m.xmile:10:8: error: in 'x': bad position '1.5'");
    assert_error("a[1:2:3]", "m.xmile:10:10: error: in 'x': expected ']' near ':'");
    assert_error("a * *", "m.xmile:10:9: error: in 'x': unexpected '*'");
    assert_error("@1", "m.xmile:10:5: error: in 'x': unexpected '@'");
}

static void test_errors(void **state)
{
    fx *f = *state;
    assert_error("1 +", "m.xmile:10:8: error: in 'x': unexpected end of equation");
    assert_error("(a + b", "m.xmile:10:11: error: in 'x': expected ')' at end of equation");
    assert_error("1 x  y + 2", "m.xmile:10:7: error: in 'x': unexpected 'x  y'");
    assert_error("(a + 1 x", "m.xmile:10:12: error: in 'x': expected ')' near 'x'");
    assert_error("IF a THEN b", "m.xmile:10:16: error: in 'x': expected 'ELSE' at end of equation");
    assert_error("IF a b ELSE c", "m.xmile:10:12: error: in 'x': expected 'THEN' near 'ELSE'");
    assert_error("1 THEN 2", "m.xmile:10:7: error: in 'x': unexpected 'THEN'");
    assert_error("a + then", "m.xmile:10:9: error: in 'x': unexpected 'then'");
    assert_error("1 2", "m.xmile:10:7: error: in 'x': unexpected '2'");
    assert_error("a # b", "m.xmile:10:7: error: in 'x': unexpected character '#'");
    assert_error("a + \x01", "m.xmile:10:9: error: in 'x': unexpected character '\\x01'");
    assert_error("!a", "m.xmile:10:5: error: in 'x': unexpected character '!'");
    assert_error("a & b", "m.xmile:10:7: error: in 'x': unexpected character '&'");
    assert_error("a + \"Heat", "m.xmile:10:9: error: in 'x': unterminated quoted name");
    assert_error("a + m.\"Heat \\\"", "m.xmile:10:11: error: in 'x': unterminated quoted name");
    assert_error(".x", "m.xmile:10:5: error: in 'x': unexpected character '.'");
    assert_error("\\x", "m.xmile:10:5: error: in 'x': unexpected character '\\'");
    assert_error("a + (", "m.xmile:10:10: error: in 'x': unexpected end of equation");
    assert_error("()", "m.xmile:10:6: error: in 'x': unexpected ')'");
    assert_error("a)", "m.xmile:10:6: error: in 'x': unexpected ')'");
    assert_error("a ^", "m.xmile:10:8: error: in 'x': unexpected end of equation");
    assert_error("(aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa b",
                 "m.xmile:10:52: error: in 'x': expected ')' at end of equation");
    assert_error("1 * (aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa] b",
                 "m.xmile:10:54: error: in 'x': expected ')' near ']'");
    assert_error("1 + aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa(",
                 "m.xmile:10:54: error: in 'x': unexpected end of equation");
    assert_error("1 + 2 ) aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa",
                 "m.xmile:10:11: error: in 'x': unexpected ')'");
    assert_error("1 + 2 3aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa",
                 "m.xmile:10:11: error: in 'x': bad number '3aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa...'");

    /* positions over line breaks: LF, CRLF and a lone CR, columns restarting at 1 */
    assert_error("a +\n  b +\n    THEN", "m.xmile:12:5: error: in 'x': unexpected 'THEN'");
    assert_error("a +\r\n  b +\r\n    THEN", "m.xmile:12:5: error: in 'x': unexpected 'THEN'");
    assert_error("a +\r  b +\r    THEN", "m.xmile:12:5: error: in 'x': unexpected 'THEN'");
    assert_error("{c\n\n} 1 +\n", "m.xmile:12:6: error: in 'x': unexpected end of equation");
    /* without a file position */
    ps_source none = {NULL, 0, 0, NULL, NULL, 0, 0};
    assert_string_equal(error_of(f, "1 +\n THEN", &none), "simple: error: unexpected 'THEN'");
    assert_string_equal(error_of(f, "", NULL), "simple: error: empty equation");
    assert_string_equal(error_of(f, NULL, NULL), "simple: error: empty equation");
}

static void test_position(void **state)
{
    (void)state;
    ps_source s = {"f", 3, 7, "v", NULL, 0, 0};
    int line, col;
    const char *t = "ab\ncd\r\nef\rgh";
    ps_position(t, &s, 0, &line, &col);
    assert_int_equal(line, 3);
    assert_int_equal(col, 7);
    ps_position(t, &s, 2, &line, &col);
    assert_int_equal(line, 3);
    assert_int_equal(col, 9);
    ps_position(t, &s, 4, &line, &col);
    assert_int_equal(line, 4);
    assert_int_equal(col, 2);
    ps_position(t, &s, 7, &line, &col); /* after CRLF */
    assert_int_equal(line, 5);
    assert_int_equal(col, 1);
    ps_position(t, &s, 11, &line, &col); /* after a lone CR */
    assert_int_equal(line, 6);
    assert_int_equal(col, 2);
    ps_position(t, &s, 1000, &line, &col); /* past the end: stops there */
    assert_int_equal(line, 6);
    assert_int_equal(col, 3);
    ps_source nocol = {"f", 3, 0, "v", NULL, 0, 0};
    ps_position(t, &nocol, 1, &line, &col); /* unknown column stays unknown on line one */
    assert_int_equal(line, 3);
    assert_int_equal(col, 0);
    ps_position(t, &nocol, 4, &line, &col);
    assert_int_equal(line, 4);
    assert_int_equal(col, 2);
}

static void test_offsets(void **state)
{
    fx *f = *state;
    ps_node *n = parse(f, "  x * -f(y)'");
    assert_non_null(n);
    assert_int_equal(n->offset, 2);                   /* the binary starts at its left side */
    assert_int_equal(n->args[1]->offset, 6);          /* the '-' */
    assert_int_equal(n->args[1]->args[0]->offset, 7); /* the transpose starts at f */
    assert_int_equal(n->args[1]->args[0]->args[0]->args[0]->offset, 9);
    n = parse(f, "IF a THEN b ELSE c");
    assert_non_null(n);
    assert_int_equal(n->offset, 0);
    assert_int_equal(n->args[2]->offset, 17);
}

static void test_long_and_deep(void **state)
{
    fx *f = *state;
    /* 10 001 terms (10 000 operators) parse; one more is refused with a message, because the
     * compiler walks trees recursively and a tree is as deep as it has operators */
    int terms = 100000;
    char *s = malloc((size_t)terms * 2 + 1);
    assert_non_null(s);
    for (int i = 0; i < terms; i++) {
        s[2 * i] = '1';
        s[2 * i + 1] = '+';
    }
    s[2 * 10001 - 1] = '\0';
    ps_node *n = parse(f, s);
    assert_non_null(n);
    int count = 1;
    while (n->kind == PS_BINARY) {
        assert_int_equal(n->args[1]->kind, PS_NUM);
        n = n->args[0];
        count++;
    }
    assert_int_equal(count, 10001);
    s[2 * 10001 - 1] = '+';
    s[2 * 10002 - 1] = '\0';
    assert_error(s, "m.xmile:10:20006: error: in 'x': "
                    "equation too long (more than 10000 operators): split it into several "
                    "variables");
    /* deep nesting is refused, not a stack overflow */
    memset(s, '(', (size_t)terms);
    s[terms] = '\0';
    assert_error(s, "m.xmile:10:105: error: in 'x': "
                    "expression nested too deeply (more than 100 levels)");
    memset(s, '-', (size_t)terms);
    assert_null(parse(f, s));
    for (int i = 0; i < terms; i++)
        s[i] = (i % 2) ? '^' : 'a';
    s[terms - 1] = '\0';
    assert_null(parse(f, s));
    /* 99 levels are fine */
    char ok[256];
    memset(ok, '(', 99);
    ok[99] = '1';
    memset(ok + 100, ')', 99);
    ok[199] = '\0';
    assert_value(ok, 1);
    free(s);
}

/* xorshift64: a fixed, portable random stream. */
static uint64_t rnd(uint64_t *x)
{
    *x ^= *x << 13;
    *x ^= *x >> 7;
    *x ^= *x << 17;
    return *x;
}

static void check_one(fx *f, const char *text)
{
    int before = sd_diags_errors(f->d);
    ps_node *n = ps_parse(text, &src_model, &f->a, f->d);
    int added = sd_diags_errors(f->d) - before;
    if (n ? added != 0 : added == 0) {
        print_error("\"%s\": tree %p with %d errors\n", text, (void *)n, added);
        fail();
    }
}

static void test_fuzz(void **state)
{
    fx *f = *state;
    static const char *const soup[] = {
        "(", ")", "[", "]", ",", ":", "*", "@", "'", "^", "-", "+", "/", "<", "<=", ">", "=",
        "<>", "!=", "IF ", "THEN ", "ELSE ", "AND ", "or ", "not ", "mod ", "a", "Heat Loss",
        "\"q\\\"x\"", "\"", "{", "}", "{c}", "1", ".5", "1e", "2.4E2", "1.2.3", "\\\n", "\\",
        " ", "\n", "\r", "\t", "f(", "x.", "\xc3\xa9", "#", "$", "_",
    };
    uint64_t x = 0x9E3779B97F4A7C15u;
    char s[200];
    for (int k = 0; k < 4000; k++) {
        /* random bytes */
        int n = (int)(rnd(&x) % 40);
        for (int i = 0; i < n; i++)
            s[i] = (char)(1 + rnd(&x) % 255);
        s[n] = '\0';
        check_one(f, s);
        /* random tokens, which reach deeper into the grammar */
        size_t len = 0;
        int m = (int)(rnd(&x) % 20);
        for (int i = 0; i < m; i++) {
            const char *w = soup[rnd(&x) % (sizeof soup / sizeof soup[0])];
            size_t wl = strlen(w);
            if (len + wl >= sizeof s)
                break;
            memcpy(s + len, w, wl);
            len += wl;
        }
        s[len] = '\0';
        check_one(f, s);
        if (k % 500 == 0) { /* keep the diagnostics list small */
            sd_diags_free(f->d);
            f->d = sd_diags_new();
        }
    }
}

/* A random tree written the way print_node writes it; parsing and printing it again must give
 * the same text, whatever the operators and their nesting. */
static void gen(sbuf *b, uint64_t *x, int depth)
{
    static const char *const ops[] = {"+", "-", "*", "/", "MOD", "^", "<", "<=", ">", ">=",
                                      "=", "<>", "AND", "OR"};
    static const char *const leaves[] = {"a", "b_c", "m.x", "größe", "7", "0", "42"};
    int pick = depth <= 0 ? 0 : (int)(rnd(x) % 8);
    switch (pick) {
    case 0: put(b, "%s", leaves[rnd(x) % (sizeof leaves / sizeof leaves[0])]); break;
    case 1: case 2: case 3:
        put(b, "(");
        gen(b, x, depth - 1);
        put(b, " %s ", ops[rnd(x) % (sizeof ops / sizeof ops[0])]);
        gen(b, x, depth - 1);
        put(b, ")");
        break;
    case 4:
        put(b, "(%s", (const char *[]){"-", "+", "NOT "}[rnd(x) % 3]);
        gen(b, x, depth - 1);
        put(b, ")");
        break;
    case 5:
        put(b, "(IF ");
        gen(b, x, depth - 1);
        put(b, " THEN ");
        gen(b, x, depth - 1);
        put(b, " ELSE ");
        gen(b, x, depth - 1);
        put(b, ")");
        break;
    case 6: {
        int n = (int)(rnd(x) % 4);
        put(b, "f%d(", n);
        for (int i = 0; i < n; i++) {
            if (i)
                put(b, ",");
            gen(b, x, depth - 1);
        }
        put(b, ")");
        break;
    }
    default:
        put(b, "v[");
        gen(b, x, depth - 1);
        put(b, ",*,*:d,@3,1:");
        gen(b, x, depth - 1);
        put(b, "]'");
        break;
    }
}

static void test_roundtrip(void **state)
{
    fx *f = *state;
    uint64_t x = 12345;
    char text[4096];
    for (int k = 0; k < 3000; k++) {
        sbuf b = {text, 0, sizeof text};
        text[0] = '\0';
        gen(&b, &x, 5);
        if (b.n >= sizeof text - 1)
            continue;
        assert_string_equal(tree(f, text), text);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_precedence, setup, teardown),
        cmocka_unit_test_setup_teardown(test_numbers, setup, teardown),
        cmocka_unit_test_setup_teardown(test_bad_numbers, setup, teardown),
        cmocka_unit_test_setup_teardown(test_names, setup, teardown),
        cmocka_unit_test_setup_teardown(test_canonical, setup, teardown),
        cmocka_unit_test_setup_teardown(test_comments_continuations, setup, teardown),
        cmocka_unit_test_setup_teardown(test_calls, setup, teardown),
        cmocka_unit_test_setup_teardown(test_subscripts, setup, teardown),
        cmocka_unit_test_setup_teardown(test_errors, setup, teardown),
        cmocka_unit_test_setup_teardown(test_position, setup, teardown),
        cmocka_unit_test_setup_teardown(test_offsets, setup, teardown),
        cmocka_unit_test_setup_teardown(test_long_and_deep, setup, teardown),
        cmocka_unit_test_setup_teardown(test_roundtrip, setup, teardown),
        cmocka_unit_test_setup_teardown(test_fuzz, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
