/* kernels: constants of the kernels in kernels.h. 2D constants derived by integrating each
 * radial profile over the disc (the 2D viscosity kernel: 2 pi C int_0^h f(r) r dr = 1 gives
 * C = 10 / (3 pi h^2)). */
#include "physics/kernels.h"

int kernel_setup(kernel_t *k, kernel_kind kind, int dim, double h)
{
    if ((dim != 2 && dim != 3) || !(h > 0.0))
        return 0;
    const double pi = M_PI;
    k->kind = kind;
    k->dim = dim;
    k->h = h;
    k->h2 = h * h;
    k->support = h;
    k->cl = 0.0;
    double h2 = h * h, h3 = h2 * h;
    switch (kind) {
    case KERNEL_POLY6: /* (4.3) with the constant the seed omits */
        k->cw = dim == 3 ? 315.0 / (64.0 * pi * h3 * h3 * h3) : 4.0 / (pi * h2 * h2 * h2 * h2);
        k->cg = -6.0 * k->cw;
        break;
    case KERNEL_SPIKY:
        k->cw = dim == 3 ? 15.0 / (pi * h3 * h3) : 10.0 / (pi * h3 * h2);
        k->cg = -3.0 * k->cw;
        break;
    case KERNEL_VISCOSITY:
        k->cw = dim == 3 ? 15.0 / (2.0 * pi * h3) : 10.0 / (3.0 * pi * h2);
        k->cg = k->cw / h;
        k->cl = dim == 3 ? 45.0 / (pi * h3 * h3) : 40.0 / (pi * h3 * h2);
        break;
    case KERNEL_LUCY:
        k->cw = dim == 3 ? 105.0 / (16.0 * pi * h3) : 5.0 / (pi * h2);
        k->cg = -12.0 * k->cw / h;
        break;
    case KERNEL_CUBIC:
        k->support = 2.0 * h;
        k->cw = dim == 3 ? 3.0 / (2.0 * pi * h3) : 15.0 / (7.0 * pi * h2);
        k->cg = k->cw / h;
        break;
    case KERNEL_WENDLAND:
        k->support = 2.0 * h;
        k->cw = dim == 3 ? 21.0 / (16.0 * pi * h3) : 7.0 / (4.0 * pi * h2);
        k->cg = -5.0 * k->cw / h;
        break;
    default: return 0;
    }
    k->support2 = k->support * k->support;
    return 1;
}
