/*
 * fmi2_run: a small FMI 2.0 co-simulation master in plain C, written against the standard's
 * headers (fmi2Functions.h, as fmpy ships them), for the cross-platform tests: built with
 * mingw-w64 it runs under wine on the FMU's Windows DLL, so the C ABI, a `file:///C:/...`
 * resource URI and Windows paths in `model_file` are exercised as a Windows tool would.
 *
 *   fmi2_run UNPACKED_FMU_DIR STOP_S STEP_S [NAME=VALUE ...]
 *
 * It reads modelDescription.xml (GUID, model identifier, every variable's name, value reference,
 * causality and type: a plain scan, enough for the FMUs it is used on), loads
 * binaries/<platform>/<id>.<ext>, sets each NAME before initialisation, steps from 0 to STOP and
 * prints every Real output after each step as CSV (time first, 17 significant digits).
 * Exit 1 on any FMI error, with the FMU's log on stderr; exit 2 on a usage error.
 */
#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

#ifdef _WIN32
#include <windows.h>
#define PLATFORM "win64"
#define EXT ".dll"
#define SEP "\\"
typedef HMODULE library_t;
static library_t open_library(const char *path) { return LoadLibraryA(path); }
static void *symbol(library_t lib, const char *name) { return (void *)GetProcAddress(lib, name); }
#else
#include <dlfcn.h>
#define PLATFORM "linux64"
#define EXT ".so"
#define SEP "/"
typedef void *library_t;
static library_t open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(library_t lib, const char *name) { return dlsym(lib, name); }
#endif

#define MAX_VARIABLES 512

typedef struct {
    char name[128];
    fmi2ValueReference vr;
    int output; /* causality="output" */
    char type;  /* 'R' Real, 'I' Integer, 'B' Boolean, 'S' String */
} variable_t;

static variable_t variables[MAX_VARIABLES];
static int n_variables = 0;

static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *text = malloc((size_t)n + 1);
    if (!text || fread(text, 1, (size_t)n, f) != (size_t)n) {
        fclose(f);
        free(text);
        return NULL;
    }
    text[n] = 0;
    fclose(f);
    return text;
}

/* the value of attribute `name` inside the tag that starts at `tag` (up to its '>') */
static int attribute(const char *tag, const char *name, char *out, size_t size) {
    const char *end = strchr(tag, '>');
    size_t len = strlen(name);
    for (const char *p = tag; p && p < end; p++) {
        if (strncmp(p, name, len) == 0 && p[len] == '=' && p[len + 1] == '"' &&
            isspace((unsigned char)p[-1])) {
            const char *v = p + len + 2;
            const char *q = strchr(v, '"');
            if (!q || (size_t)(q - v) >= size) return 0;
            memcpy(out, v, (size_t)(q - v));
            out[q - v] = 0;
            return 1;
        }
    }
    return 0;
}

static int parse_description(const char *xml, char *guid, char *id) {
    const char *root = strstr(xml, "<fmiModelDescription");
    const char *cs = strstr(xml, "<CoSimulation");
    if (!root || !cs || !attribute(root, "guid", guid, 128) ||
        !attribute(cs, "modelIdentifier", id, 128))
        return 0;
    for (const char *p = strstr(xml, "<ScalarVariable"); p; p = strstr(p + 1, "<ScalarVariable")) {
        if (n_variables == MAX_VARIABLES) return 0;
        variable_t *v = &variables[n_variables];
        char vr[32] = "", causality[32] = "";
        if (!attribute(p, "name", v->name, sizeof v->name) ||
            !attribute(p, "valueReference", vr, sizeof vr))
            return 0;
        attribute(p, "causality", causality, sizeof causality);
        v->vr = (fmi2ValueReference)strtoul(vr, NULL, 10);
        v->output = strcmp(causality, "output") == 0;
        const char *child = strchr(p, '>') + 1;
        while (*child && isspace((unsigned char)*child)) child++;
        v->type = strncmp(child, "<Real", 5) == 0      ? 'R'
                  : strncmp(child, "<Integer", 8) == 0 ? 'I'
                  : strncmp(child, "<Boolean", 8) == 0 ? 'B'
                                                       : 'S';
        n_variables++;
    }
    return 1;
}

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env;
    va_list args;
    va_start(args, message);
    fprintf(stderr, "[%s %s %d] ", instance ? instance : "?", category ? category : "?",
            (int)status);
    vfprintf(stderr, message, args);
    fputc('\n', stderr);
    va_end(args);
}

/* file:///C:/dir/resources (Windows) or file:///dir/resources, spaces and the like %-encoded */
static void resource_uri(const char *dir, char *out, size_t size) {
    size_t n = (size_t)snprintf(out, size, "file://%s", dir[0] == '/' ? "" : "/");
    for (const char *p = dir; *p && n + 4 < size; p++) {
        unsigned char c = (unsigned char)*p;
        if (c == '\\') c = '/';
        if (isalnum(c) || strchr("-._~/:", c))
            out[n++] = (char)c;
        else
            n += (size_t)snprintf(out + n, size - n, "%%%02X", c);
    }
    snprintf(out + n, size - n, "/resources/");
}

#define LOAD(name)                                                                \
    name##TYPE *name = (name##TYPE *)symbol(lib, #name);                         \
    if (!name) {                                                                  \
        fprintf(stderr, "error: %s exports no %s\n", library, #name);           \
        return 1;                                                                 \
    }

#define CHECK(call)                                                              \
    do {                                                                         \
        fmi2Status s_ = (call);                                                  \
        if (s_ > fmi2Warning) {                                                  \
            fprintf(stderr, "error: %s returned status %d\n", #call, (int)s_); \
            return 1;                                                            \
        }                                                                        \
    } while (0)

int main(int argc, char **argv) {
    if (argc < 4) {
        fprintf(stderr, "usage: fmi2_run UNPACKED_FMU_DIR STOP_S STEP_S [NAME=VALUE ...]\n");
        return 2;
    }
    const char *dir = argv[1];
    double stop = atof(argv[2]), step = atof(argv[3]);
    if (!(stop > 0 && step > 0)) {
        fprintf(stderr, "error: STOP_S and STEP_S must be positive\n");
        return 2;
    }
    char path[4096], guid[128], id[128], library[4096], uri[8192];
    snprintf(path, sizeof path, "%s" SEP "modelDescription.xml", dir);
    char *xml = read_file(path);
    if (!xml || !parse_description(xml, guid, id)) {
        fprintf(stderr, "error: cannot read %s\n", path);
        return 1;
    }
    snprintf(library, sizeof library, "%s" SEP "binaries" SEP PLATFORM SEP "%s" EXT, dir, id);
    library_t lib = open_library(library);
    if (!lib) {
        fprintf(stderr, "error: cannot load %s\n", library);
        return 1;
    }
    LOAD(fmi2Instantiate)
    LOAD(fmi2SetupExperiment)
    LOAD(fmi2EnterInitializationMode)
    LOAD(fmi2ExitInitializationMode)
    LOAD(fmi2SetReal)
    LOAD(fmi2SetBoolean)
    LOAD(fmi2SetString)
    LOAD(fmi2GetReal)
    LOAD(fmi2DoStep)
    LOAD(fmi2Terminate)
    LOAD(fmi2FreeInstance)
    resource_uri(dir, uri, sizeof uri);
    fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    fmi2Component c = fmi2Instantiate("c-master", fmi2CoSimulation, guid, uri, &callbacks,
                                      fmi2False, fmi2False);
    if (!c) {
        fprintf(stderr, "error: fmi2Instantiate returned NULL (resources %s)\n", uri);
        return 1;
    }
    CHECK(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, stop));
    for (int a = 4; a < argc; a++) {
        char *eq = strchr(argv[a], '=');
        if (!eq) {
            fprintf(stderr, "error: %s is not NAME=VALUE\n", argv[a]);
            return 2;
        }
        *eq = 0;
        const char *value = eq + 1;
        variable_t *v = NULL;
        for (int i = 0; i < n_variables; i++)
            if (strcmp(variables[i].name, argv[a]) == 0) v = &variables[i];
        if (!v) {
            fprintf(stderr, "error: the FMU has no variable %s\n", argv[a]);
            return 1;
        }
        if (v->type == 'R') {
            fmi2Real x = atof(value);
            CHECK(fmi2SetReal(c, &v->vr, 1, &x));
        } else if (v->type == 'B') {
            fmi2Boolean b = strcmp(value, "true") == 0 || strcmp(value, "1") == 0;
            CHECK(fmi2SetBoolean(c, &v->vr, 1, &b));
        } else {
            fmi2String s = value;
            CHECK(fmi2SetString(c, &v->vr, 1, &s));
        }
    }
    CHECK(fmi2EnterInitializationMode(c));
    CHECK(fmi2ExitInitializationMode(c));
    printf("time");
    for (int i = 0; i < n_variables; i++)
        if (variables[i].output && variables[i].type == 'R') printf(",%s", variables[i].name);
    printf("\n");
    long steps = (long)(stop / step + 0.5);
    for (long k = 0; k <= steps; k++) {
        double t = k * step;
        if (k > 0) CHECK(fmi2DoStep(c, (k - 1) * step, step, fmi2True));
        printf("%.17g", t);
        for (int i = 0; i < n_variables; i++) {
            if (!variables[i].output || variables[i].type != 'R') continue;
            fmi2Real x;
            CHECK(fmi2GetReal(c, &variables[i].vr, 1, &x));
            printf(",%.17g", x);
        }
        printf("\n");
    }
    CHECK(fmi2Terminate(c));
    fmi2FreeInstance(c);
    free(xml);
    return 0;
}
