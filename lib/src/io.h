/* io: temporary shim until every file includes the io/ header it needs. */
#ifndef SPH_IO_H
#define SPH_IO_H

#include "io/energy_log.h"
#include "io/files.h"
#include "io/snapshot.h"
#include "io/xdmf.h"

#endif
