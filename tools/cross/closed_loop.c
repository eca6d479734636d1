/*
 * A closed loop of a controller FMU and a plant FMU, loaded as an importer
 * loads them (LoadLibrary on Windows, dlopen elsewhere), through the C API
 * of FMI 2.0 or FMI 3.0 Co-Simulation. `cargo xtask test` builds it for
 * every platform the FMUs ship for, runs it where each binary runs (natively,
 * under Wine, under QEMU) and compares the trajectories (tools/src/cross.rs).
 *
 * The loop is the README's Gauss-Seidel master: per communication step read
 * the plant's measured position and velocity, set them on the controller,
 * read the controller's force (direct feedthrough), set it on the plant,
 * step the controller, step the plant. It knows nothing of the models: the
 * value references, the settings and the experiment come from the command
 * line, which the xtask takes from the variable tables.
 *
 *   closed_loop FMI DIR STEPS H CONTROLLER TOKEN PLANT TOKEN VRS [SETTING...]
 *
 *   FMI       2 or 3
 *   DIR       the directory holding CONTROLLER.dll / PLANT.so (the FMUs' binaries)
 *   STEPS H   the number of communication steps and their size (s)
 *   TOKEN     the GUID (FMI 2.0) or instantiationToken (FMI 3.0) of the FMU before it
 *   VRS       cx,cv,cf,cr,px,pv,pf: the controller's position, velocity and force,
 *             its `reached`, the plant's measured position and velocity, its force
 *   SETTING   c:VR=TYPE:VALUE or p:VR=TYPE:VALUE, set in initialisation mode, where
 *             TYPE is r (Real / Float64), i (Integer / Int32), e (an enumeration by
 *             number: Integer in FMI 2.0, Int64 in FMI 3.0) or b (Boolean, 0 or 1)
 *
 * Output, one line per communication point before its step: the bits of the
 * measured position, the measured velocity and the force as 16 hex digits,
 * then `reached` (0 or 1). Any status other than OK ends the run with the
 * FMU's logged messages on stderr and exit status 1.
 */
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
#define LIBRARY_SUFFIX ".dll"
#else
#include <dlfcn.h>
#define LIBRARY_SUFFIX ".so"
#endif

/* The FMI types this harness needs (FMI 2.0 fmi2TypesPlatform.h and FMI 3.0
 * fmi3PlatformTypes.h), written out so that it needs no headers. */
typedef void *Instance;
typedef unsigned int ValueReference;
typedef int Status; /* fmi2Status and fmi3Status: 0 = OK */

/* FMI 2.0 */
typedef int fmi2Boolean;
typedef void (*fmi2Logger)(void *, const char *, Status, const char *, const char *, ...);
typedef struct {
    fmi2Logger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, Status);
    void *componentEnvironment;
} fmi2CallbackFunctions;

/* FMI 3.0 */
typedef void (*fmi3LogMessageCallback)(void *, Status, const char *, const char *);

static void fail(const char *what)
{
    fprintf(stderr, "closed_loop: %s\n", what);
    exit(1);
}

static void fmi2_log(void *env, const char *instance, Status status, const char *category,
                     const char *format, ...)
{
    va_list args;
    (void)env;
    fprintf(stderr, "[%s %s %d] ", instance ? instance : "?", category ? category : "?", status);
    va_start(args, format);
    vfprintf(stderr, format, args);
    va_end(args);
    fputc('\n', stderr);
}

static void fmi3_log(void *env, Status status, const char *category, const char *message)
{
    fprintf(stderr, "[%s %s %d] %s\n", (const char *)env, category ? category : "?", status,
            message ? message : "");
}

static void *load(const char *dir, const char *id)
{
    char path[4096];
    void *library;
    snprintf(path, sizeof path, "%s/%s%s", dir, id, LIBRARY_SUFFIX);
#ifdef _WIN32
    library = (void *)LoadLibraryA(path);
#else
    library = dlopen(path, RTLD_NOW | RTLD_LOCAL);
#endif
    if (!library) {
        fprintf(stderr, "closed_loop: cannot load %s\n", path);
        exit(1);
    }
    return library;
}

static void *symbol(void *library, const char *name)
{
#ifdef _WIN32
    void *f = (void *)GetProcAddress((HMODULE)library, name);
#else
    void *f = dlsym(library, name);
#endif
    if (!f) {
        fprintf(stderr, "closed_loop: the library does not export %s\n", name);
        exit(1);
    }
    return f;
}

/* One FMU: its instance and the functions the loop calls, of either standard. */
typedef struct {
    int fmi;
    Instance instance;
    Status (*get_real)(Instance, const ValueReference *, size_t, double *);
    Status (*set_real)(Instance, const ValueReference *, size_t, const double *);
    Status (*set_integer)(Instance, const ValueReference *, size_t, const int *);
    Status (*get_boolean2)(Instance, const ValueReference *, size_t, fmi2Boolean *);
    Status (*set_boolean2)(Instance, const ValueReference *, size_t, const fmi2Boolean *);
    Status (*exit_init)(Instance);
    Status (*terminate)(Instance);
    void (*free_instance)(Instance);
    /* FMI 2.0 */
    Status (*do_step2)(Instance, double, double, fmi2Boolean);
    /* FMI 3.0: the array functions take nValues after the values */
    Status (*get_float64)(Instance, const ValueReference *, size_t, double *, size_t);
    Status (*set_float64)(Instance, const ValueReference *, size_t, const double *, size_t);
    Status (*set_int32)(Instance, const ValueReference *, size_t, const int32_t *, size_t);
    Status (*set_int64)(Instance, const ValueReference *, size_t, const int64_t *, size_t);
    Status (*get_boolean3)(Instance, const ValueReference *, size_t, bool *, size_t);
    Status (*set_boolean3)(Instance, const ValueReference *, size_t, const bool *, size_t);
    Status (*do_step3)(Instance, double, double, bool, bool *, bool *, bool *, double *);
} Fmu;

static fmi2CallbackFunctions callbacks2 = {fmi2_log, calloc, free, NULL, NULL};

static void check(Status s, const char *what)
{
    if (s != 0) {
        fprintf(stderr, "closed_loop: %s returned status %d\n", what, s);
        exit(1);
    }
}

static Fmu open_fmu(int fmi, const char *dir, const char *id, const char *token)
{
    Fmu f;
    void *lib = load(dir, id);
    memset(&f, 0, sizeof f);
    f.fmi = fmi;
    if (fmi == 2) {
        Instance (*instantiate)(const char *, int, const char *, const char *,
                                const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean) =
            symbol(lib, "fmi2Instantiate");
        Status (*setup)(Instance, fmi2Boolean, double, double, fmi2Boolean, double) =
            symbol(lib, "fmi2SetupExperiment");
        Status (*enter_init)(Instance) = symbol(lib, "fmi2EnterInitializationMode");
        f.get_real = symbol(lib, "fmi2GetReal");
        f.set_real = symbol(lib, "fmi2SetReal");
        f.set_integer = symbol(lib, "fmi2SetInteger");
        f.get_boolean2 = symbol(lib, "fmi2GetBoolean");
        f.set_boolean2 = symbol(lib, "fmi2SetBoolean");
        f.exit_init = symbol(lib, "fmi2ExitInitializationMode");
        f.do_step2 = symbol(lib, "fmi2DoStep");
        f.terminate = symbol(lib, "fmi2Terminate");
        f.free_instance = symbol(lib, "fmi2FreeInstance");
        /* fmi2CoSimulation = 1; no resources are needed by these models */
        f.instance = instantiate(id, 1, token, "file:///", &callbacks2, 0, 0);
        if (!f.instance)
            fail("fmi2Instantiate returned NULL");
        check(setup(f.instance, 0, 0.0, 0.0, 0, 0.0), "fmi2SetupExperiment");
        check(enter_init(f.instance), "fmi2EnterInitializationMode");
    } else {
        Instance (*instantiate)(const char *, const char *, const char *, bool, bool, bool, bool,
                                const ValueReference *, size_t, void *, fmi3LogMessageCallback,
                                void *) = symbol(lib, "fmi3InstantiateCoSimulation");
        Status (*enter_init)(Instance, bool, double, double, bool, double) =
            symbol(lib, "fmi3EnterInitializationMode");
        f.get_float64 = symbol(lib, "fmi3GetFloat64");
        f.set_float64 = symbol(lib, "fmi3SetFloat64");
        f.set_int32 = symbol(lib, "fmi3SetInt32");
        f.set_int64 = symbol(lib, "fmi3SetInt64");
        f.get_boolean3 = symbol(lib, "fmi3GetBoolean");
        f.set_boolean3 = symbol(lib, "fmi3SetBoolean");
        f.exit_init = symbol(lib, "fmi3ExitInitializationMode");
        f.do_step3 = symbol(lib, "fmi3DoStep");
        f.terminate = symbol(lib, "fmi3Terminate");
        f.free_instance = symbol(lib, "fmi3FreeInstance");
        f.instance = instantiate(id, token, NULL, false, false, false, false, NULL, 0,
                                 (void *)id, fmi3_log, NULL);
        if (!f.instance)
            fail("fmi3InstantiateCoSimulation returned NULL");
        check(enter_init(f.instance, false, 0.0, 0.0, false, 0.0), "fmi3EnterInitializationMode");
    }
    return f;
}

static double get_real(const Fmu *f, ValueReference vr)
{
    double x;
    if (f->fmi == 2)
        check(f->get_real(f->instance, &vr, 1, &x), "fmi2GetReal");
    else
        check(f->get_float64(f->instance, &vr, 1, &x, 1), "fmi3GetFloat64");
    return x;
}

static void set_real(const Fmu *f, ValueReference vr, double x)
{
    if (f->fmi == 2)
        check(f->set_real(f->instance, &vr, 1, &x), "fmi2SetReal");
    else
        check(f->set_float64(f->instance, &vr, 1, &x, 1), "fmi3SetFloat64");
}

static int get_boolean(const Fmu *f, ValueReference vr)
{
    if (f->fmi == 2) {
        fmi2Boolean b;
        check(f->get_boolean2(f->instance, &vr, 1, &b), "fmi2GetBoolean");
        return b != 0;
    } else {
        bool b;
        check(f->get_boolean3(f->instance, &vr, 1, &b, 1), "fmi3GetBoolean");
        return b;
    }
}

/* c:VR=TYPE:VALUE */
static void apply(const Fmu *controller, const Fmu *plant, const char *setting)
{
    char which, type;
    unsigned vr;
    int n = 0;
    const Fmu *f;
    const char *value;
    if (sscanf(setting, "%c:%u=%c:%n", &which, &vr, &type, &n) != 3 || n == 0)
        fail("a setting is c:VR=TYPE:VALUE or p:VR=TYPE:VALUE");
    f = which == 'c' ? controller : which == 'p' ? plant : NULL;
    if (!f)
        fail("a setting starts with c: (controller) or p: (plant)");
    value = setting + n;
    switch (type) {
    case 'r':
        set_real(f, vr, strtod(value, NULL));
        break;
    case 'i':
    case 'e': {
        long x = strtol(value, NULL, 10);
        if (f->fmi == 2) {
            int v = (int)x;
            check(f->set_integer(f->instance, &vr, 1, &v), "fmi2SetInteger");
        } else if (type == 'i') {
            int32_t v = (int32_t)x;
            check(f->set_int32(f->instance, &vr, 1, &v, 1), "fmi3SetInt32");
        } else {
            int64_t v = x;
            check(f->set_int64(f->instance, &vr, 1, &v, 1), "fmi3SetInt64");
        }
        break;
    }
    case 'b':
        if (f->fmi == 2) {
            fmi2Boolean v = strtol(value, NULL, 10) != 0;
            check(f->set_boolean2(f->instance, &vr, 1, &v), "fmi2SetBoolean");
        } else {
            bool v = strtol(value, NULL, 10) != 0;
            check(f->set_boolean3(f->instance, &vr, 1, &v, 1), "fmi3SetBoolean");
        }
        break;
    default:
        fail("a setting's TYPE is r, i, e or b");
    }
}

static void step(const Fmu *f, double t, double h)
{
    if (f->fmi == 2) {
        check(f->do_step2(f->instance, t, h, 1), "fmi2DoStep");
    } else {
        bool event, terminate, early;
        double last;
        check(f->do_step3(f->instance, t, h, true, &event, &terminate, &early, &last),
              "fmi3DoStep");
    }
}

static uint64_t bits(double x)
{
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    return b;
}

int main(int argc, char **argv)
{
    unsigned cx, cv, cf, cr, px, pv, pf;
    long steps, k;
    double h;
    int fmi, i;
    Fmu controller, plant;
    if (argc < 10)
        fail("usage: closed_loop FMI DIR STEPS H CONTROLLER TOKEN PLANT TOKEN VRS [SETTING...]");
    fmi = atoi(argv[1]);
    if (fmi != 2 && fmi != 3)
        fail("FMI is 2 or 3");
    steps = strtol(argv[3], NULL, 10);
    h = strtod(argv[4], NULL);
    if (sscanf(argv[9], "%u,%u,%u,%u,%u,%u,%u", &cx, &cv, &cf, &cr, &px, &pv, &pf) != 7)
        fail("VRS is cx,cv,cf,cr,px,pv,pf");
    controller = open_fmu(fmi, argv[2], argv[5], argv[6]);
    plant = open_fmu(fmi, argv[2], argv[7], argv[8]);
    for (i = 10; i < argc; i++)
        apply(&controller, &plant, argv[i]);
    check(controller.exit_init(controller.instance), "exit initialisation mode (controller)");
    check(plant.exit_init(plant.instance), "exit initialisation mode (plant)");
    for (k = 0; k < steps; k++) {
        double t = (double)k * h;
        double x = get_real(&plant, px), v = get_real(&plant, pv), force;
        set_real(&controller, cx, x);
        set_real(&controller, cv, v);
        force = get_real(&controller, cf);
        set_real(&plant, pf, force);
        printf("%016" PRIx64 " %016" PRIx64 " %016" PRIx64 " %d\n", bits(x), bits(v),
               bits(force), get_boolean(&controller, cr));
        step(&controller, t, h);
        step(&plant, t, h);
    }
    check(controller.terminate(controller.instance), "terminate (controller)");
    check(plant.terminate(plant.instance), "terminate (plant)");
    controller.free_instance(controller.instance);
    plant.free_instance(plant.instance);
    return 0;
}
