/*
 * tf_import.h - what the transfer-function importers share with the
 * dispatcher (tf_load.c) and the presets (presets.c). Internal.
 */
#ifndef SW_TF_IMPORT_H
#define SW_TF_IMPORT_H

#include "transfer.h"

/* The spacing that 3D Slicer's per-millimetre units are converted with:
   vol's smallest voxel spacing, 1 for NULL. */
double tf_import_spacing(const sw_volume *vol);

/* A 3D Slicer volume property's text into tf (tf_slicer.c); spacing as
   tf_import_spacing gives it. On failure tf is unchanged. */
sw_status tf_slicer_parse(sw_transfer *tf, const char *text, size_t len, const char *name,
                          double spacing);

/* Whether text looks like a volume property at all: its first line a
   lone 0 or 1 and its seventh a count and numbers. For the dispatcher's
   check of a name's extension against its content. */
int tf_slicer_sniff(const char *text, size_t len);

#endif /* SW_TF_IMPORT_H */
