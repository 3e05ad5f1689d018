/* A small FMI 2.0 Co-Simulation master for the tests and the benchmark:
 * unzips an FMU (libzip) into a scratch directory, reads what it needs of
 * modelDescription.xml (the GUID, the modelIdentifier, each variable's
 * name, value reference, causality and type), loads
 * binaries/linux64/<modelIdentifier>.so with dlopen and looks up every
 * function the standard requires of a Co-Simulation FMU. */
#ifndef FMU_MASTER_H
#define FMU_MASTER_H

#include <stddef.h>

#include "fmi2.h"

typedef struct fm_var {
  char *name, *causality, *type; /* type: "Real", "Integer", ... */
  unsigned vr;
} fm_var;

typedef struct fm_fmu {
  char dir[4096]; /* where it is unzipped */
  char uri[4200]; /* file:// URI of its resources */
  char *xml;      /* modelDescription.xml */
  char guid[128], id[160], fmi_version[16];
  fm_var *vars;
  size_t n_vars;
  void *so;
  fmi2GetTypesPlatformTYPE *getTypesPlatform;
  fmi2GetVersionTYPE *getVersion;
  fmi2SetDebugLoggingTYPE *setDebugLogging;
  fmi2InstantiateTYPE *instantiate;
  fmi2FreeInstanceTYPE *freeInstance;
  fmi2SetupExperimentTYPE *setupExperiment;
  fmi2EnterInitializationModeTYPE *enterInitializationMode;
  fmi2ExitInitializationModeTYPE *exitInitializationMode;
  fmi2TerminateTYPE *terminate;
  fmi2ResetTYPE *reset;
  fmi2GetRealTYPE *getReal;
  fmi2GetIntegerTYPE *getInteger;
  fmi2GetBooleanTYPE *getBoolean;
  fmi2GetStringTYPE *getString;
  fmi2SetRealTYPE *setReal;
  fmi2SetIntegerTYPE *setInteger;
  fmi2SetBooleanTYPE *setBoolean;
  fmi2SetStringTYPE *setString;
  fmi2GetFMUstateTYPE *getFMUstate;
  fmi2SetFMUstateTYPE *setFMUstate;
  fmi2FreeFMUstateTYPE *freeFMUstate;
  fmi2SerializedFMUstateSizeTYPE *serializedFMUstateSize;
  fmi2SerializeFMUstateTYPE *serializeFMUstate;
  fmi2DeSerializeFMUstateTYPE *deSerializeFMUstate;
  fmi2GetDirectionalDerivativeTYPE *getDirectionalDerivative;
  fmi2SetRealInputDerivativesTYPE *setRealInputDerivatives;
  fmi2GetRealOutputDerivativesTYPE *getRealOutputDerivatives;
  fmi2DoStepTYPE *doStep;
  fmi2CancelStepTYPE *cancelStep;
  fmi2GetStatusTYPE *getStatus;
  fmi2GetRealStatusTYPE *getRealStatus;
  fmi2GetIntegerStatusTYPE *getIntegerStatus;
  fmi2GetBooleanStatusTYPE *getBooleanStatus;
  fmi2GetStringStatusTYPE *getStringStatus;
} fm_fmu;

/* Opens path; 0 on success, else -1 with why filled. Close with fm_close
 * in either case. */
int fm_open(fm_fmu *f, const char *path, char *why, size_t len);
void fm_close(fm_fmu *f);
/* The variable named name, or NULL. */
const fm_var *fm_find(const fm_fmu *f, const char *name);

/* A logger that keeps the last message of each instance environment (an
 * fm_log) and counts the calls; it prints nothing unless verbose. */
typedef struct fm_log {
  char last[4096], category[64];
  int status, calls, verbose;
} fm_log;
void fm_logger(fmi2ComponentEnvironment env, fmi2String instance,
               fmi2Status status, fmi2String category, fmi2String message, ...);
/* Callbacks for fmi2Instantiate that log into lg. */
fmi2CallbackFunctions fm_callbacks(fm_log *lg);

/* Runs a shell command line; its exit status (-1 if it did not run). */
int fm_system(const char *cmd);

#endif
