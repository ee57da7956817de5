/* fuzz_equation.c: libFuzzer target for the equation lexer and parser (engine/lexer.c,
 * parser.c): any bytes as one equation's text, in XMILE's syntax and in Vensim's. A tree comes back, or NULL with an error in the
 * diagnostics; the tree's names are canonical and its positions inside the text. */
#include "fuzzfile.h"

#include "arena.h"
#include "parser.h"

static void check(const ps_node *n, size_t len)
{
    if (!n)
        return;
    if (n->offset < 0 || (size_t)n->offset > len)
        abort();
    for (int i = 0; i < n->nargs; i++)
        check(n->args[i], len);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = fz_text(data, size);
    if (!text)
        return 0;
    ar_arena a;
    ar_init(&a);
    sd_diags *d = sd_diags_new();
    /* XMILE's syntax, then Vensim's (the .mdl reader's), over the same text */
    for (int vensim = 0; vensim < 2; vensim++) {
        ps_source src = {"fuzz.xmile", 1, 1, "x", NULL, 0, vensim};
        int before = sd_diags_errors(d);
        ps_node *n = ps_parse(text, &src, NULL, &a, d);
        if (!n && sd_diags_errors(d) == before && !a.failed)
            abort(); /* a refusal must say why */
        check(n, strlen(text));
    }
    sd_diags_free(d);
    ar_free(&a);
    free(text);
    return 0;
}
