#include "dm_plugin.h"

#include <dlfcn.h>
#include <stdio.h>

int dm_plugin_load(dm_registry *reg, const char *path, dm_error *err) {
  void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char *why = dlerror();
    return dm_error_set(err, DM_EINPUT, "cannot load plugin '%s': %s", path,
                        why ? why : "unknown error");
  }
  const int *abi = dlsym(h, "dm_plugin_abi");
  const dm_component_type *const *types = dlsym(h, "dm_plugin_types");
  int rc = DM_OK;
  if (!abi || !types)
    rc = dm_error_set(err, DM_EINPUT,
                      "plugin '%s' does not export %s (see "
                      "docs/custom-components.md)",
                      path, !abi ? "dm_plugin_abi" : "dm_plugin_types");
  else {
    char what[sizeof err->msg];
    snprintf(what, sizeof what, "plugin '%s'", path);
    rc = dm_registry_abi_check(*abi, what, "rebuild it against this version",
                               err);
  }
  size_t before = dm_registry_count(reg);
  if (!rc && (rc = dm_registry_add_all(reg, types, err)))
    dm_error_prefix(err, "plugin '%s': ", path);
  if (!rc)
    rc = dm_registry_keep_handle(reg, h, err);
  if (rc) {
    /* No type may outlive the library it lives in. */
    dm_registry_truncate(reg, before);
    dlclose(h);
  }
  return rc;
}
