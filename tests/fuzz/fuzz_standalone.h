/* The standalone driver of a fuzz target (-DPARLOCO_FUZZ_STANDALONE, any C99 compiler, also
 * under valgrind or qemu-user): `NAME N [SEED]` runs N pseudo-random inputs of up to
 * FZ_STANDALONE_MAX_SIZE - 1 bytes (splitmix64, so a run is reproducible), `NAME FILE...`
 * replays saved inputs (a libFuzzer crash file). Included once, after the target's
 * LLVMFuzzerTestOneInput, by tests/fuzz/fuzz_main.c and tests/fuzz/folder/fuzz_folder.c;
 * FZ_STANDALONE_NAME names the program in its messages. */
#ifndef PARLOCO_FUZZ_STANDALONE_H
#define PARLOCO_FUZZ_STANDALONE_H
#ifdef PARLOCO_FUZZ_STANDALONE
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

static uint64_t splitmix64(uint64_t *state)
{
    uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

int main(int argc, char **argv)
{
    static uint8_t buffer[FZ_STANDALONE_BUFFER];
    if (argc >= 2 && argv[1][0] >= '0' && argv[1][0] <= '9') {
        const long count = strtol(argv[1], NULL, 10);
        uint64_t state = argc >= 3 ? (uint64_t)strtoull(argv[2], NULL, 10) : 1u;
        long run;
        for (run = 0; run < count; ++run) {
            const size_t size = (size_t)(splitmix64(&state) % FZ_STANDALONE_MAX_SIZE);
            size_t k;
            for (k = 0; k < size; ++k) {
                buffer[k] = (uint8_t)(splitmix64(&state) >> 56);
            }
            LLVMFuzzerTestOneInput(buffer, size);
        }
        printf(FZ_STANDALONE_NAME ": %ld random inputs, all checks passed\n", count);
        return 0;
    }
    {
        int k;
        for (k = 1; k < argc; ++k) {
            FILE *f = fopen(argv[k], "rb");
            size_t size;
            if (f == NULL) {
                fprintf(stderr, "cannot open %s\n", argv[k]);
                return 2;
            }
            size = fread(buffer, 1, sizeof buffer, f);
            fclose(f);
            LLVMFuzzerTestOneInput(buffer, size);
        }
        printf(FZ_STANDALONE_NAME ": %d file input(s), all checks passed\n", argc - 1);
    }
    return 0;
}
#endif
#endif /* PARLOCO_FUZZ_STANDALONE_H */
