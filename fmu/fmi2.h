/* The FMI 2.0 C interface, declared for damperlab from the text of the
 * standard (Functional Mock-up Interface for Model Exchange and
 * Co-Simulation, version 2.0: sections 2.1.2 to 2.1.9 for the types and
 * the common functions, 3.2.2 for fmi2EventInfo, 4.2 for Co-Simulation).
 * Only what a Co-Simulation FMU shipped as a shared object needs: the
 * functions carry no model-identifier prefix (section 2.1.1), and the
 * types are the standard's "default" platform (fmi2GetTypesPlatform).
 *
 * The FMU's binary (fmu/fmu_runtime.c) defines every function below (the
 * Model Exchange ones are not part of it); the test masters (tests/fmu)
 * use the typedefs of the function pointers to look them up with dlsym. */
#ifndef DM_FMI2_H
#define DM_FMI2_H

#include <stddef.h>

#define fmi2TypesPlatform "default"
#define fmi2Version "2.0"

/* 2.1.2 Platform dependent definitions */
typedef void *fmi2Component;            /* an instance of the FMU */
typedef void *fmi2ComponentEnvironment; /* the master's, for the logger */
typedef void *fmi2FMUstate;             /* a saved state of an instance */
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char *fmi2String; /* '\0' terminated, UTF-8 */
typedef char fmi2Byte;
#define fmi2True 1
#define fmi2False 0

/* 2.1.3 Status returned by functions */
typedef enum {
  fmi2OK,
  fmi2Warning,
  fmi2Discard,
  fmi2Error,
  fmi2Fatal,
  fmi2Pending
} fmi2Status;

/* 2.1.5 Creation, destruction and logging of instances */
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;

typedef void (*fmi2CallbackLogger)(
    fmi2ComponentEnvironment componentEnvironment, fmi2String instanceName,
    fmi2Status status, fmi2String category, fmi2String message, ...);
typedef void *(*fmi2CallbackAllocateMemory)(size_t nobj, size_t size);
typedef void (*fmi2CallbackFreeMemory)(void *obj);
typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment componentEnvironment,
                                 fmi2Status status);

typedef struct {
  fmi2CallbackLogger logger;
  fmi2CallbackAllocateMemory allocateMemory;
  fmi2CallbackFreeMemory freeMemory;
  fmi2StepFinished stepFinished;
  fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

/* 3.2.2 (Model Exchange; declared for completeness) */
typedef struct {
  fmi2Boolean newDiscreteStatesNeeded;
  fmi2Boolean terminateSimulation;
  fmi2Boolean nominalsOfContinuousStatesChanged;
  fmi2Boolean valuesOfContinuousStatesChanged;
  fmi2Boolean nextEventTimeDefined;
  fmi2Real nextEventTime; /* if nextEventTimeDefined */
} fmi2EventInfo;

/* 4.2.3 Status information from a Co-Simulation slave */
typedef enum {
  fmi2DoStepStatus,
  fmi2PendingStatus,
  fmi2LastSuccessfulTime,
  fmi2Terminated
} fmi2StatusKind;

/* The functions' types, as a master looks them up. */
typedef const char *fmi2GetTypesPlatformTYPE(void);
typedef const char *fmi2GetVersionTYPE(void);
typedef fmi2Status fmi2SetDebugLoggingTYPE(fmi2Component c,
                                           fmi2Boolean loggingOn,
                                           size_t nCategories,
                                           const fmi2String categories[]);
typedef fmi2Component
fmi2InstantiateTYPE(fmi2String instanceName, fmi2Type fmuType,
                    fmi2String fmuGUID, fmi2String fmuResourceLocation,
                    const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                    fmi2Boolean loggingOn);
typedef void fmi2FreeInstanceTYPE(fmi2Component c);
typedef fmi2Status
fmi2SetupExperimentTYPE(fmi2Component c, fmi2Boolean toleranceDefined,
                        fmi2Real tolerance, fmi2Real startTime,
                        fmi2Boolean stopTimeDefined, fmi2Real stopTime);
typedef fmi2Status fmi2EnterInitializationModeTYPE(fmi2Component c);
typedef fmi2Status fmi2ExitInitializationModeTYPE(fmi2Component c);
typedef fmi2Status fmi2TerminateTYPE(fmi2Component c);
typedef fmi2Status fmi2ResetTYPE(fmi2Component c);
typedef fmi2Status fmi2GetRealTYPE(fmi2Component c,
                                   const fmi2ValueReference vr[], size_t nvr,
                                   fmi2Real value[]);
typedef fmi2Status fmi2GetIntegerTYPE(fmi2Component c,
                                      const fmi2ValueReference vr[], size_t nvr,
                                      fmi2Integer value[]);
typedef fmi2Status fmi2GetBooleanTYPE(fmi2Component c,
                                      const fmi2ValueReference vr[], size_t nvr,
                                      fmi2Boolean value[]);
typedef fmi2Status fmi2GetStringTYPE(fmi2Component c,
                                     const fmi2ValueReference vr[], size_t nvr,
                                     fmi2String value[]);
typedef fmi2Status fmi2SetRealTYPE(fmi2Component c,
                                   const fmi2ValueReference vr[], size_t nvr,
                                   const fmi2Real value[]);
typedef fmi2Status fmi2SetIntegerTYPE(fmi2Component c,
                                      const fmi2ValueReference vr[], size_t nvr,
                                      const fmi2Integer value[]);
typedef fmi2Status fmi2SetBooleanTYPE(fmi2Component c,
                                      const fmi2ValueReference vr[], size_t nvr,
                                      const fmi2Boolean value[]);
typedef fmi2Status fmi2SetStringTYPE(fmi2Component c,
                                     const fmi2ValueReference vr[], size_t nvr,
                                     const fmi2String value[]);
typedef fmi2Status fmi2GetFMUstateTYPE(fmi2Component c, fmi2FMUstate *state);
typedef fmi2Status fmi2SetFMUstateTYPE(fmi2Component c, fmi2FMUstate state);
typedef fmi2Status fmi2FreeFMUstateTYPE(fmi2Component c, fmi2FMUstate *state);
typedef fmi2Status fmi2SerializedFMUstateSizeTYPE(fmi2Component c,
                                                  fmi2FMUstate state,
                                                  size_t *size);
typedef fmi2Status fmi2SerializeFMUstateTYPE(fmi2Component c,
                                             fmi2FMUstate state,
                                             fmi2Byte serializedState[],
                                             size_t size);
typedef fmi2Status fmi2DeSerializeFMUstateTYPE(fmi2Component c,
                                               const fmi2Byte serializedState[],
                                               size_t size,
                                               fmi2FMUstate *state);
typedef fmi2Status fmi2GetDirectionalDerivativeTYPE(
    fmi2Component c, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
    const fmi2ValueReference vKnown_ref[], size_t nKnown,
    const fmi2Real dvKnown[], fmi2Real dvUnknown[]);
typedef fmi2Status
fmi2SetRealInputDerivativesTYPE(fmi2Component c, const fmi2ValueReference vr[],
                                size_t nvr, const fmi2Integer order[],
                                const fmi2Real value[]);
typedef fmi2Status
fmi2GetRealOutputDerivativesTYPE(fmi2Component c, const fmi2ValueReference vr[],
                                 size_t nvr, const fmi2Integer order[],
                                 fmi2Real value[]);
typedef fmi2Status fmi2DoStepTYPE(fmi2Component c,
                                  fmi2Real currentCommunicationPoint,
                                  fmi2Real communicationStepSize,
                                  fmi2Boolean noSetFMUStatePriorToCurrentPoint);
typedef fmi2Status fmi2CancelStepTYPE(fmi2Component c);
typedef fmi2Status fmi2GetStatusTYPE(fmi2Component c, const fmi2StatusKind s,
                                     fmi2Status *value);
typedef fmi2Status
fmi2GetRealStatusTYPE(fmi2Component c, const fmi2StatusKind s, fmi2Real *value);
typedef fmi2Status fmi2GetIntegerStatusTYPE(fmi2Component c,
                                            const fmi2StatusKind s,
                                            fmi2Integer *value);
typedef fmi2Status fmi2GetBooleanStatusTYPE(fmi2Component c,
                                            const fmi2StatusKind s,
                                            fmi2Boolean *value);
typedef fmi2Status fmi2GetStringStatusTYPE(fmi2Component c,
                                           const fmi2StatusKind s,
                                           fmi2String *value);

/* The functions themselves, exported by the FMU's shared object. */
#if defined(DM_FMI2_EXPORT)
#define FMI2_API __attribute__((visibility("default")))
#else
#define FMI2_API
#endif

FMI2_API fmi2GetTypesPlatformTYPE fmi2GetTypesPlatform;
FMI2_API fmi2GetVersionTYPE fmi2GetVersion;
FMI2_API fmi2SetDebugLoggingTYPE fmi2SetDebugLogging;
FMI2_API fmi2InstantiateTYPE fmi2Instantiate;
FMI2_API fmi2FreeInstanceTYPE fmi2FreeInstance;
FMI2_API fmi2SetupExperimentTYPE fmi2SetupExperiment;
FMI2_API fmi2EnterInitializationModeTYPE fmi2EnterInitializationMode;
FMI2_API fmi2ExitInitializationModeTYPE fmi2ExitInitializationMode;
FMI2_API fmi2TerminateTYPE fmi2Terminate;
FMI2_API fmi2ResetTYPE fmi2Reset;
FMI2_API fmi2GetRealTYPE fmi2GetReal;
FMI2_API fmi2GetIntegerTYPE fmi2GetInteger;
FMI2_API fmi2GetBooleanTYPE fmi2GetBoolean;
FMI2_API fmi2GetStringTYPE fmi2GetString;
FMI2_API fmi2SetRealTYPE fmi2SetReal;
FMI2_API fmi2SetIntegerTYPE fmi2SetInteger;
FMI2_API fmi2SetBooleanTYPE fmi2SetBoolean;
FMI2_API fmi2SetStringTYPE fmi2SetString;
FMI2_API fmi2GetFMUstateTYPE fmi2GetFMUstate;
FMI2_API fmi2SetFMUstateTYPE fmi2SetFMUstate;
FMI2_API fmi2FreeFMUstateTYPE fmi2FreeFMUstate;
FMI2_API fmi2SerializedFMUstateSizeTYPE fmi2SerializedFMUstateSize;
FMI2_API fmi2SerializeFMUstateTYPE fmi2SerializeFMUstate;
FMI2_API fmi2DeSerializeFMUstateTYPE fmi2DeSerializeFMUstate;
FMI2_API fmi2GetDirectionalDerivativeTYPE fmi2GetDirectionalDerivative;
FMI2_API fmi2SetRealInputDerivativesTYPE fmi2SetRealInputDerivatives;
FMI2_API fmi2GetRealOutputDerivativesTYPE fmi2GetRealOutputDerivatives;
FMI2_API fmi2DoStepTYPE fmi2DoStep;
FMI2_API fmi2CancelStepTYPE fmi2CancelStep;
FMI2_API fmi2GetStatusTYPE fmi2GetStatus;
FMI2_API fmi2GetRealStatusTYPE fmi2GetRealStatus;
FMI2_API fmi2GetIntegerStatusTYPE fmi2GetIntegerStatus;
FMI2_API fmi2GetBooleanStatusTYPE fmi2GetBooleanStatus;
FMI2_API fmi2GetStringStatusTYPE fmi2GetStringStatus;

#endif
