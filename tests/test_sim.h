// A simulation handle for the suites that drive the library from a scene text and then read
// its state: created, loaded, initialised with no outputs, destroyed. No test logic here.
#pragma once
#include <string>

#include <gtest/gtest.h>

#include "sph/sph.h"
#include "state.h"

namespace sphtest {
struct Sim {
    sph_sim *sim = nullptr;
    Sim() { sph_sim_create(&sim); }
    ~Sim() { sph_sim_destroy(sim); }
    Sim(const Sim &) = delete;
    Sim &operator=(const Sim &) = delete;
    // Load `text` (named `name` in messages) and initialise, writing nothing.
    sph_status start(const std::string &text, const char *name = "test.yaml")
    {
        sph_status st = sph_sim_load_scene_text(sim, text.c_str(), name);
        if (st != SPH_OK)
            return st;
        sph_run_options o{};
        o.write_outputs = 0;
        return sph_sim_init(sim, &o, nullptr);
    }
    sph_status run_to_end()
    {
        while (!sph_sim_done(sim)) {
            sph_status st = sph_sim_step(sim);
            if (st != SPH_OK)
                return st;
        }
        return SPH_OK;
    }
    // A registry field by its index (sim->f.*), this rank's rows.
    template <class T> T *field(int f) const { return (T *)fields_data(&sim->reg, f); }
    // A field through the public API, by name (*n its length).
    const double *field(const char *name, size_t *n) const
    {
        const void *d = nullptr;
        int comp = 0;
        char type = 0;
        EXPECT_EQ(sph_sim_field(sim, name, &d, n, &comp, &type), SPH_OK) << name;
        return (const double *)d;
    }
};
} // namespace sphtest
