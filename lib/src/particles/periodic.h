/* periodic: periodic boundaries. Positions wrap into the domain along every periodic axis,
 * and the particles within reach of a periodic face get image copies beyond the opposite
 * face, shifted by the period, for the neighbour passes (as the MPI halo gives copies of
 * the next rank's particles). With several ranks and a periodic slab axis, the images
 * across that axis are the halo itself (particles/decomp wraps the first and last ranks'
 * exchange and shifts what arrives with periodic_image).
 *
 * Invariants:
 * - The grid (cells_setup_periodic) has a whole number of cells per period and CELLS_REACH
 *   pad layers beyond each periodic face. periodic_wrap puts every position into the
 *   domain's layers [pad, n - pad), and periodic_image puts every image into the pads on
 *   its side (a position a rounding would put on the wrong side of a face is moved by one
 *   unit in the last place), so the images never mix with the particles they copy, and
 *   one rank or several compute the same image positions bit for bit.
 * - The images of an axis are made from the particles and the images of the axes before
 *   it (corners get images of images); every image remembers its root, the real particle
 *   it copies, and a refresh copies the named fields from the roots.
 * - The local array during a rate evaluation is the owned particles and their images in
 *   (cell, id) order (then the MPI halo around them); periodic_strip leaves the owned
 *   particles in (cell, id) order. With no periodic axis nothing here runs. */
#ifndef SPH_PERIODIC_H
#define SPH_PERIODIC_H

#include <stddef.h>
#include <stdint.h>

#include "particles/cells.h"
#include "particles/fields.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct periodic_state {
    int on;        /* some axis is periodic */
    int local[3];  /* axes imaged here (the periodic ones; not the slab axis under MPI) */
    int wrap_slab; /* the slab axis is periodic and several ranks share it */
    size_t nimg;   /* images in the local array */
    size_t base;   /* index of the first owned-or-image particle (after the MPI halo below) */
    size_t n_local; /* owned particles and their images */
    int64_t *root;  /* per particle of [base, base + n_local): -1 real, else its root's index */
    size_t cap;
} periodic_state;

void periodic_free(periodic_state *ps);

/* Position coordinate x along periodic axis k shifted by dir (+1 or -1) periods, in the pad
 * layers on that side. */
double periodic_image(const cells_grid *g, int k, double x, int dir);
/* Wraps the n positions (n x dim) into the domain along every periodic axis. */
void periodic_wrap(const cells_grid *g, double *x, size_t n);
/* Appends the images of the n sorted particles along ps->local's axes, then sorts and
 * permutes the whole array into (cell, id) order (the grid then indexes it). 0 on memory. */
int periodic_build(periodic_state *ps, fields_registry *r, cells_grid *g, int f_pos,
                   int f_id);
/* The local array was permuted (perm: new -> old over n particles) or shifted (the halo
 * below, of nlo particles, was put in front): the images' indices follow. 0 on memory. */
int periodic_permuted(periodic_state *ps, const uint32_t *perm, size_t n);
void periodic_shifted(periodic_state *ps, size_t nlo);
/* Copies the listed fields from every image's root. */
void periodic_refresh(const periodic_state *ps, fields_registry *r, const int *fields,
                      int nfields);
/* Removes the images (the array holds the owned particles and images only). */
void periodic_strip(periodic_state *ps, fields_registry *r);

#ifdef __cplusplus
}
#endif
#endif
