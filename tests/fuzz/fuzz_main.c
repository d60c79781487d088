/* Entry points of the C fuzz harness.
 *
 * - libFuzzer (clang -fsanitize=fuzzer,address,undefined): LLVMFuzzerTestOneInput.
 * - Standalone (-DPARLOCO_FUZZ_STANDALONE, any C99 compiler, also under valgrind or
 *   qemu-user): `fuzz_parloco N [SEED]` runs N pseudo-random inputs (splitmix64, so a run is
 *   reproducible), `fuzz_parloco FILE...` replays saved inputs (a libFuzzer crash file). */
#include "fuzz_parloco.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The first byte picks the module family: one in four inputs goes to IMPASS, one in eight to
 * the stance fit, one in eight to the stance forward displacement and one in sixteen to the
 * tracker (first byte 4 mod 16), each family taking first
 * bytes that were STriDER's before it, so that the saved regressions keep their family (none of
 * those of tests/fuzz/regressions/ from before a family was added starts with its bytes). */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 0 && data[0] % 4 == 3) {
        parloco_fuzz_impass(data + 1, size - 1);
    } else if (size > 0 && data[0] % 8 == 6) {
        parloco_fuzz_stance(data + 1, size - 1);
    } else if (size > 0 && data[0] % 8 == 2) {
        parloco_fuzz_stance_fk(data + 1, size - 1);
    } else if (size > 0 && data[0] % 16 == 4) {
        parloco_fuzz_tracker(data + 1, size - 1);
    } else {
        parloco_fuzz_strider(data + (size > 0), size - (size > 0));
    }
    return 0;
}

#ifdef PARLOCO_FUZZ_STANDALONE
static uint64_t splitmix64(uint64_t *state)
{
    uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

int main(int argc, char **argv)
{
    static uint8_t buffer[1 << 16];
    if (argc >= 2 && argv[1][0] >= '0' && argv[1][0] <= '9') {
        const long count = strtol(argv[1], NULL, 10);
        uint64_t state = argc >= 3 ? (uint64_t)strtoull(argv[2], NULL, 10) : 1u;
        long run;
        for (run = 0; run < count; ++run) {
            const size_t size = (size_t)(splitmix64(&state) % 600u);
            size_t k;
            for (k = 0; k < size; ++k) {
                buffer[k] = (uint8_t)(splitmix64(&state) >> 56);
            }
            LLVMFuzzerTestOneInput(buffer, size);
        }
        printf("fuzz_parloco: %ld random inputs, all checks passed\n", count);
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
        printf("fuzz_parloco: %d file input(s), all checks passed\n", argc - 1);
    }
    return 0;
}
#endif
