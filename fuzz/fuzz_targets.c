/* Fuzz targets for every parser of the project (seed corpora and run lengths: scripts/fuzz.sh). File-based
 * readers (IGES and STEP through sc_model_load, which dispatches by extension; VTU) get the bytes through one
 * temporary file per process with the format's extension, in /dev/shm where it exists (no disk I/O per run).
 */
#include "fuzz_targets.h"

#include "io/gismo_xml.h"
#include "io/mesh_import.h"
#include "io/vtu.h"
#include "render/camera.h"
#include "splinecast/sc_material.h"
#include "splinecast/sc_model.h"
#include "splinecast/sc_scene.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* LeakSanitizer's built-in suppressions for every binary with the targets (fuzz_*, and
 * test_fuzz_regressions under -DSC_SANITIZE=ON): libassimp 5.2's STL reader leaks the mesh it
 * was building (2 allocations, 2464 bytes for tests/fuzz-regressions/stl/truncated-facet.stl)
 * when a truncated ASCII file makes it throw; the scene it returns is NULL, so there is
 * nothing of it the caller could free. The fast unwinder stops in libstdc++'s operator new
 * (no frame pointers), so the report names only that frame: operator new is suppressed, which
 * in these binaries is assimp alone (the project is C; assimp is the only C++ library it
 * links). Leaks of the project's own allocations (malloc/calloc from C) are still reported. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void)
{
    return "leak:libassimp.so\nleak:libstdc++.so\n";
}

/* Writes the bytes to this process's temporary file ending in ext; NULL when it cannot. */
static const char *temp_file(const uint8_t *data, size_t size, const char *ext)
{
    static char path[256];
    const char *dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm"
                      : getenv("TMPDIR")            ? getenv("TMPDIR")
                                                    : "/tmp";
    snprintf(path, sizeof path, "%s/sc_fuzz_%ld%s", dir, (long)getpid(), ext);
    FILE *f = fopen(path, "wb");
    if (!f)
        return NULL;
    size_t n = size ? fwrite(data, 1, size, f) : 0;
    if (fclose(f) != 0 || n != size)
        return NULL;
    return path;
}

/* A failed parse must say why: an empty message is a bug the harness reports by crashing. */
static void check_error(int failed, const sc_error *err)
{
    if (failed && !err->message[0])
        abort();
}

/* A model file through the public loader (parse, partial import, Bézier extraction). Every
 * warning must be readable and carry a message. */
static int run_model(const uint8_t *data, size_t size, const char *ext)
{
    const char *path = temp_file(data, size, ext);
    if (!path)
        return 0;
    sc_model *m = NULL;
    sc_error err = {0};
    sc_status st = sc_model_load(path, NULL, &m, &err);
    check_error(st != SC_OK, &err);
    for (int i = 0; st == SC_OK && i < sc_model_warning_count(m); ++i) {
        sc_error w;
        if (sc_model_warning(m, i, &w) != SC_OK || !w.message[0])
            abort();
    }
    sc_model_destroy(m);
    unlink(path);
    return 0;
}

static int run_iges(const uint8_t *data, size_t size)
{
    return run_model(data, size, ".igs");
}

static int run_step(const uint8_t *data, size_t size)
{
    return run_model(data, size, ".stp");
}

static int run_gismo(const uint8_t *data, size_t size)
{
    sc_volume_model *m = NULL;
    sc_error err = {0};
    sc_status st = sc_gismo_xml_read_memory((const char *)data, size, "fuzz.xml", &m, &err);
    check_error(st != SC_OK, &err);
    sc_volume_model_destroy(m);
    return 0;
}

static int run_vtu(const uint8_t *data, size_t size)
{
    const char *path = temp_file(data, size, ".vtu");
    if (!path)
        return 0;
    sc_volume_model *m = NULL;
    sc_error err = {0};
    sc_status st = sc_vtu_read(path, &m, &err);
    check_error(st != SC_OK, &err);
    sc_volume_model_destroy(m);
    unlink(path);
    return 0;
}

/* Meshes go through assimp (src/io/mesh_import.c), which reads from a path. */
static int run_stl(const uint8_t *data, size_t size)
{
    const char *path = temp_file(data, size, ".stl");
    if (!path)
        return 0;
    sc_mesh_import im = {0};
    sc_error err = {0};
    sc_status st = sc_mesh_import_file(path, &im, &err);
    check_error(st != SC_OK, &err);
    sc_mesh_import_free(&im);
    unlink(path);
    return 0;
}

/* Camera JSON (--camera files and render sidecars): text, so NUL-terminated here. */
static int run_camera(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    sc_camera cam = {0};
    sc_error err = {0};
    sc_status st = sc_camera_from_json(text, "fuzz.json", &cam, &err);
    check_error(st != SC_OK, &err);
    free(text);
    return 0;
}

/* Material JSON (sc_material_parse: typed uniforms, GLSL stages; PNG paths resolve against a folder
 * with no PNG in it, so a sampler2D default is a located I/O error, not a read of real files). */
static int run_material(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    sc_material *m = NULL;
    sc_error err = {0};
    sc_status st = sc_material_parse(text, "fuzz.json", "/nonexistent", &m, &err);
    check_error(st != SC_OK, &err);
    sc_material_destroy(m);
    free(text);
    return 0;
}

/* Scene JSON (docs/scene.md) through the public loader: objects, materials, lights, ambient,
 * camera. Object paths are relative to the temporary file's folder, where no model lies, so
 * what is fuzzed is the scene reader and its error paths, not the model readers again. */
static int run_scene(const uint8_t *data, size_t size)
{
    const char *path = temp_file(data, size, ".json");
    if (!path)
        return 0;
    sc_scene *s = NULL;
    sc_error err = {0};
    if (sc_scene_create(&(sc_scene_desc){0}, &s, &err) != SC_OK)
        abort();
    sc_camera cam;
    bool has_camera = false;
    sc_status st = sc_scene_load_json(s, path, &cam, &has_camera, &err);
    check_error(st != SC_OK, &err);
    sc_scene_destroy(s);
    unlink(path);
    return 0;
}

const sc_fuzz_target sc_fuzz_targets[] = {
    {"iges", run_iges}, {"step", run_step},     {"gismo", run_gismo},       {"vtu", run_vtu},
    {"stl", run_stl},   {"camera", run_camera}, {"material", run_material}, {"scene", run_scene},
};
const int sc_fuzz_target_count = (int)(sizeof sc_fuzz_targets / sizeof *sc_fuzz_targets);

const sc_fuzz_target *sc_fuzz_target_find(const char *name)
{
    for (int i = 0; i < sc_fuzz_target_count; ++i)
        if (!strcmp(sc_fuzz_targets[i].name, name))
            return &sc_fuzz_targets[i];
    return NULL;
}
