/* The fuzz targets, one per module family; fuzz_main.c dispatches to them. */
#ifndef PARLOCO_FUZZ_H
#define PARLOCO_FUZZ_H

#include <stddef.h>
#include <stdint.h>

#include <stdio.h>
#include <stdlib.h>

void parloco_fuzz_strider(const uint8_t *data, size_t size);
void parloco_fuzz_impass(const uint8_t *data, size_t size);
void parloco_fuzz_stance(const uint8_t *data, size_t size);
void parloco_fuzz_stance_fk(const uint8_t *data, size_t size);
void parloco_fuzz_tracker(const uint8_t *data, size_t size);

#endif /* PARLOCO_FUZZ_H */
