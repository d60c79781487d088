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

#define FZ_STANDALONE_NAME "fuzz_parloco"
#define FZ_STANDALONE_BUFFER (1 << 16)
#define FZ_STANDALONE_MAX_SIZE 600u
#include "fuzz_standalone.h"
