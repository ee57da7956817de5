/* binding.h: what the files of mountlib/ share of the template binding (template.c, prefix
 * ml_): the edits of an XMILE file that put a library part into a mount type of a SIMPLE
 * template, for sd_xmile_rewrite. Private to the toolkit's library. */
#ifndef SIMPLE_ML_BINDING_H
#define SIMPLE_ML_BINDING_H

#include "shock.h"

/* per part: its three curves, then its damping and Eq. 11 deflections per axis, then its two
 * strokes */
#define ML_PART_EDITS (SD_MOUNT_AXES + 2 * SD_MOUNT_AXES + 2)

/* The changes, with the text they point to. */
typedef struct {
    sd_xmile_change ch[ML_PART_EDITS];
    char vars[ML_PART_EDITS][64];  /* the variables */
    char subs[ML_PART_EDITS][160]; /* the elements' subscripts */
    char nums[ML_PART_EDITS][40];  /* the constants' new equations */
} ml_part_edit;

/* Fills e with the changes that put p into type; e->ch then points into e and into p. */
void ml_part_edit_make(ml_part_edit *e, const char *type, const sd_mount *p);

#endif
