/* libFuzzer target: the bytes are a scene's text, parsed (scene_parse) and finalized
 * (model_finalize_scene: the scene's own checks, then its scheme's) as `sph check` and
 * sph_sim_init do; then freed. Any outcome but a crash, a leak or a hang is fine: a bad
 * scene is an SPH_ERR_INPUT with a message. Built with -DSPH_BUILD_FUZZ=ON
 * (tests/fuzz/run_fuzz.sh). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "scene/scene.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* scene_parse takes a nul-terminated text: an embedded nul ends it, as in a file. */
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    scene s;
    sph_error err;
    memset(&s, 0, sizeof s);
    memset(&err, 0, sizeof err);
    if (scene_parse(&s, text, "fuzz.yaml", &err) == SPH_OK)
        (void)model_finalize_scene(&s, 0, 0, &err);
    scene_free(&s);
    free(text);
    return 0;
}
