/* A minimal FMI 2.0 Co-Simulation master in C, run by tests/fmu_old_glibc.rs inside an old
 * distribution's root (chroot), so it is built for glibc 2.17 with zig:
 *
 *     cargo-zigbuild zig cc -- -target x86_64-linux-gnu.2.17 loader.c -o loader -ldl
 *
 * usage: loader SO GUID RESOURCE_URI VR STEPS
 *
 * dlopens the FMU binary SO, checks fmi2GetVersion() == "2.0", instantiates with GUID and
 * RESOURCE_URI, runs setup / enter / exit initialization and STEPS doSteps of 5 ms from t = 0,
 * reads the Real with value reference VR, checks it is finite, terminates and frees. Prints
 * `version=2.0 steps=N value=X` (X with 17 significant digits) and exits 0; on any failure it
 * prints what failed (the dlerror() text, the status, the FMU's log) and exits 1. */

#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The few FMI 2.0 types needed here (fmi2TypesPlatform.h / fmi2FunctionTypes.h). */
typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef const char *fmi2String;
typedef int fmi2Boolean;
typedef double fmi2Real;
typedef unsigned int fmi2ValueReference;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String,
                                   fmi2String, ...);
typedef struct {
  fmi2CallbackLogger logger;
  void *(*allocateMemory)(size_t, size_t);
  void (*freeMemory)(void *);
  void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
  fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String format, ...) {
  va_list args;
  (void)env;
  fprintf(stderr, "[%s %s status %d] ", instance ? instance : "?", category ? category : "?",
          (int)status);
  va_start(args, format);
  vfprintf(stderr, format, args);
  va_end(args);
  fputc('\n', stderr);
}

static void *lib;

static void *sym(const char *name) {
  void *p = dlsym(lib, name);
  if (!p) {
    fprintf(stderr, "loader: %s not found in the FMU binary: %s\n", name, dlerror());
    exit(1);
  }
  return p;
}

#define CHECK(call)                                                                    \
  do {                                                                                 \
    fmi2Status s_ = (call);                                                            \
    if (s_ != fmi2OK) {                                                                \
      fprintf(stderr, "loader: %s returned status %d, not fmi2OK\n", #call, (int)s_); \
      exit(1);                                                                         \
    }                                                                                  \
  } while (0)

int main(int argc, char **argv) {
  if (argc != 6) {
    fprintf(stderr, "usage: loader SO GUID RESOURCE_URI VR STEPS\n");
    return 2;
  }
  const char *so = argv[1], *guid = argv[2], *resources = argv[3];
  fmi2ValueReference vr = (fmi2ValueReference)strtoul(argv[4], NULL, 10);
  long steps = strtol(argv[5], NULL, 10);

  lib = dlopen(so, RTLD_NOW | RTLD_LOCAL);
  if (!lib) {
    fprintf(stderr, "loader: dlopen failed: %s\n", dlerror());
    return 1;
  }

  const char *(*getVersion)(void) = sym("fmi2GetVersion");
  fmi2Component (*instantiate)(fmi2String, fmi2Type, fmi2String, fmi2String,
                               const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean) =
      sym("fmi2Instantiate");
  fmi2Status (*setup)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) =
      sym("fmi2SetupExperiment");
  fmi2Status (*enterInit)(fmi2Component) = sym("fmi2EnterInitializationMode");
  fmi2Status (*exitInit)(fmi2Component) = sym("fmi2ExitInitializationMode");
  fmi2Status (*doStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) = sym("fmi2DoStep");
  fmi2Status (*getReal)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *) =
      sym("fmi2GetReal");
  fmi2Status (*terminate)(fmi2Component) = sym("fmi2Terminate");
  void (*freeInstance)(fmi2Component) = sym("fmi2FreeInstance");

  const char *version = getVersion();
  if (!version || strcmp(version, "2.0") != 0) {
    fprintf(stderr, "loader: fmi2GetVersion() = \"%s\", not \"2.0\"\n", version ? version : "(null)");
    return 1;
  }

  fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
  fmi2Component c = instantiate("old-glibc", fmi2CoSimulation, guid, resources, &callbacks, 0, 0);
  if (!c) {
    fprintf(stderr, "loader: fmi2Instantiate returned NULL\n");
    return 1;
  }
  CHECK(setup(c, 0, 0.0, 0.0, 0, 0.0));
  CHECK(enterInit(c));
  CHECK(exitInit(c));
  const fmi2Real h = 0.005;
  for (long k = 0; k < steps; k++) CHECK(doStep(c, (fmi2Real)k * h, h, 1));
  fmi2Real value = NAN;
  CHECK(getReal(c, &vr, 1, &value));
  if (!isfinite(value)) {
    fprintf(stderr, "loader: value reference %u is %g after %ld steps, not finite\n", vr, value,
            steps);
    return 1;
  }
  CHECK(terminate(c));
  freeInstance(c);
  printf("version=%s steps=%ld value=%.17g\n", version, steps, value);
  return 0;
}
