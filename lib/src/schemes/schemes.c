/* schemes: the table of schemes (scheme.h). Adding a scheme: its file and one line here. */
#include "schemes/scheme.h"

extern const scheme_ops scheme_graphics, scheme_wcsph;

static const scheme_ops *const table[] = {&scheme_graphics, &scheme_wcsph};

const scheme_ops *scheme_for(scene_scheme id)
{
    for (size_t k = 0; k < sizeof table / sizeof table[0]; k++)
        if (table[k]->id == id)
            return table[k];
    return NULL;
}
