/* kernels: the smoothing kernels W(r, h) of docs/METHOD.md (2.16, 2.17, 4.3-4.5) and Wendland C2,
 * in 2D and 3D, as small inline functions of the pair distance.
 *
 * Invariants:
 * - Each kernel has unit integral over its support in its dimension (tests integrate it).
 * - kernel_w takes r^2 so density sums need no square root; the derivative and laplacian
 *   take r > 0 (the gradient direction is undefined at r = 0: callers skip the self pair).
 * - `support` is where W vanishes: h for the Müller kernels and Lucy, 2h for the cubic
 *   spline and Wendland C2. The neighbour grid uses the largest support of the scene.
 * - Constants are computed once in kernel_setup; the inline functions only evaluate. */
#ifndef SPH_KERNELS_H
#define SPH_KERNELS_H

#include <math.h>


#ifdef __cplusplus
extern "C" {
#endif

/* The kernels (their names in scenes: scene/keys.c). */
typedef enum kernel_kind {
    KERNEL_POLY6 = 0,
    KERNEL_SPIKY,
    KERNEL_VISCOSITY,
    KERNEL_LUCY,
    KERNEL_CUBIC,    /* cubic spline, support 2h */
    KERNEL_WENDLAND, /* Wendland C2, support 2h */
    KERNEL_COUNT
} kernel_kind;

typedef struct kernel_t {
    kernel_kind kind;
    int dim;
    double h, h2;
    double support, support2;
    double cw; /* normalisation of W */
    double cg; /* factor of dW/dr */
    double cl; /* factor of the laplacian (viscosity kernel) */
} kernel_t;

/* Fills k; returns 0 for an unknown kind or dim, or h <= 0. */
int kernel_setup(kernel_t *k, kernel_kind kind, int dim, double h);

/* W(r) with r^2 given; 0 outside the support. */
static inline double kernel_w(const kernel_t *k, double r2)
{
    if (r2 >= k->support2)
        return 0.0;
    switch (k->kind) {
    case KERNEL_POLY6: {
        double d = k->h2 - r2;
        return k->cw * d * d * d;
    }
    case KERNEL_SPIKY: {
        double d = k->h - sqrt(r2);
        return k->cw * d * d * d;
    }
    case KERNEL_VISCOSITY: {
        double r = sqrt(r2);
        if (r == 0.0)
            return INFINITY; /* the viscosity kernel is singular at 0 (h/2r term) */
        double q = r / k->h;
        return k->cw * (-0.5 * q * q * q + q * q + 0.5 / q - 1.0);
    }
    case KERNEL_LUCY: {
        double q = sqrt(r2) / k->h, d = 1.0 - q;
        return k->cw * (1.0 + 3.0 * q) * d * d * d;
    }
    case KERNEL_CUBIC: {
        double q = sqrt(r2) / k->h;
        if (q < 1.0)
            return k->cw * (2.0 / 3.0 - q * q + 0.5 * q * q * q);
        double d = 2.0 - q;
        return k->cw * d * d * d / 6.0;
    }
    case KERNEL_WENDLAND: {
        double q = sqrt(r2) / k->h, d = 1.0 - 0.5 * q, d2 = d * d;
        return k->cw * d2 * d2 * (2.0 * q + 1.0);
    }
    default: return 0.0;
    }
}

/* dW/dr at r > 0; grad W(x_i - x_j) = kernel_dwdr(r) * (x_i - x_j) / r. */
static inline double kernel_dwdr(const kernel_t *k, double r)
{
    if (r >= k->support)
        return 0.0;
    switch (k->kind) {
    case KERNEL_POLY6: {
        double d = k->h2 - r * r;
        return k->cg * r * d * d; /* cg = -6 C */
    }
    case KERNEL_SPIKY: {
        double d = k->h - r;
        return k->cg * d * d; /* cg = -3 C */
    }
    case KERNEL_VISCOSITY: {
        double q = r / k->h;
        return k->cg * (-1.5 * q * q + 2.0 * q - 0.5 / (q * q)); /* cg = C / h */
    }
    case KERNEL_LUCY: {
        double q = r / k->h, d = 1.0 - q;
        return k->cg * q * d * d; /* cg = -12 a / h */
    }
    case KERNEL_CUBIC: {
        double q = r / k->h;
        if (q < 1.0)
            return k->cg * (-2.0 * q + 1.5 * q * q); /* cg = a / h */
        double d = 2.0 - q;
        return k->cg * (-0.5 * d * d);
    }
    case KERNEL_WENDLAND: {
        double q = r / k->h, d = 1.0 - 0.5 * q;
        return k->cg * q * d * d * d; /* cg = -5 a / h */
    }
    default: return 0.0;
    }
}

/* Laplacian of W at r > 0. For the viscosity kernel it is Müller's linear form
 * cl (h - r): in 3D the exact laplacian away from r = 0 (45/(pi h^6)); in 2D the exact
 * laplacian has an h/(2 r^3) term that is not integrable, so the 2D form is the linear one
 * with the constant 40/(pi h^5) that gives the same second moment as in 3D,
 * integral r^2 lapW dV = 2 dim, which makes sum m_j/rho_j (v_j - v_i) lapW a consistent
 * estimate of lap v. For the other kernels it is the exact W'' + (dim-1) W'/r. */
static inline double kernel_lap(const kernel_t *k, double r)
{
    if (r >= k->support)
        return 0.0;
    if (k->kind == KERNEL_VISCOSITY)
        return k->cl * (k->h - r);
    /* Generic: second derivative by the closed forms. */
    double w1 = kernel_dwdr(k, r), w2;
    switch (k->kind) {
    case KERNEL_POLY6: {
        double d = k->h2 - r * r; /* W' = -6C r d^2, W'' = -6C (d^2 - 4 r^2 d) */
        w2 = k->cg * (d * d - 4.0 * r * r * d);
        break;
    }
    case KERNEL_SPIKY: w2 = -2.0 * k->cg * (k->h - r); break; /* W'' = 6C (h - r) */
    case KERNEL_LUCY: {
        double q = r / k->h; /* W' = cg q (1-q)^2 -> W'' = cg/h (1-q)(1-3q) */
        w2 = k->cg / k->h * (1.0 - q) * (1.0 - 3.0 * q);
        break;
    }
    case KERNEL_CUBIC: {
        double q = r / k->h;
        w2 = q < 1.0 ? k->cg / k->h * (-2.0 + 3.0 * q) : k->cg / k->h * (2.0 - q);
        break;
    }
    case KERNEL_WENDLAND: {
        double q = r / k->h, d = 1.0 - 0.5 * q; /* (q d^3)' = d^3 - 1.5 q d^2 */
        w2 = k->cg / k->h * (d * d * d - 1.5 * q * d * d);
        break;
    }
    default: w2 = 0.0;
    }
    return w2 + (k->dim - 1) * w1 / r;
}

#ifdef __cplusplus
}
#endif
#endif
