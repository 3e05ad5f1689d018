#include "dm_version.h"

#include "dm_component.h"

const char *dm_version(void) { return DAMPERLAB_VERSION; }

int dm_abi_version(void) { return DM_ABI_VERSION; }
