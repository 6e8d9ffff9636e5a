// Test oracle (tests only, never linked into the library): face counts of STEP files as Open
// CASCADE's STEPControl_Reader reads them. One process for all files, so the corpus test pays
// OCCT's start-up once. Output: one line per file, "<path>\t<faces>\t<area>" or "<path>\tFAIL";
// area: the sum of the faces' areas (BRepGProp::SurfaceProperties, square millimetres).
// With --faces FILE it prints one line per face of FILE, in TopExp_Explorer order:
// "<index>\t<surface type>\t<wires>\t<area>\t<#id>" (GeomAbs_SurfaceType number; area by
// BRepGProp::SurfaceProperties, in the file's unit as OCCT scales it, i.e. square millimetres;
// #id: the STEP entity the face was transferred from, as Splinecast's sc_face.entity, -1 where
// OCCT's transfer map has none, e.g. a face its shape healing made), so that per-face areas can
// be compared by entity where the two readers list faces in different orders.
// With --stl OUT DEFLECTION FILE it instead meshes FILE with BRepMesh (linear deflection in the
// file's unit as OCCT scales it, i.e. millimetres; angular 0.05 rad) and writes a binary STL.
// Faces are counted with TopExp_Explorer over the transferred shape, i.e. every placement of
// a part counts, as Splinecast's importer counts them. Each file is read in a forked child, so
// that a file OCCT crashes on (a corrupt one) is reported as FAIL instead of ending the run.
#include <BRepAdaptor_Surface.hxx>
#include <BRepGProp.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <GProp_GProps.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <STEPControl_Reader.hxx>
#include <Standard_Failure.hxx>
#include <StepData_StepModel.hxx>
#include <StlAPI_Writer.hxx>
#include <TopAbs_ShapeEnum.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Shape.hxx>
#include <TopoDS_TShape.hxx>
#include <TransferBRep.hxx>
#include <Transfer_TransientProcess.hxx>
#include <XSControl_TransferReader.hxx>
#include <XSControl_WorkSession.hxx>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sys/wait.h>
#include <unistd.h>

static double face_area(const TopoDS_Shape &face)
{
    GProp_GProps props;
    BRepGProp::SurfaceProperties(face, props);
    return props.Mass();
}

/* The file as OCCT's STEP reader transfers it (ReadFile + TransferRoots + OneShape); false when it
 * cannot read it. Throws what OCCT throws. */
static bool read_shape(STEPControl_Reader &reader, const char *path, TopoDS_Shape *shape)
{
    if (reader.ReadFile(path) != IFSelect_RetDone)
        return false;
    reader.TransferRoots();
    *shape = reader.OneShape();
    return true;
}

static bool read_shape(const char *path, TopoDS_Shape *shape)
{
    STEPControl_Reader reader;
    return read_shape(reader, path, shape);
}

/* The #id of the entity each transferred face came from, by the face's TShape (shared by all
 * its placements and orientations). */
static std::map<const TopoDS_TShape *, int> face_ids(STEPControl_Reader &reader)
{
    std::map<const TopoDS_TShape *, int> ids;
    Handle(Transfer_TransientProcess) tp = reader.WS()->TransferReader()->TransientProcess();
    Handle(StepData_StepModel) model = Handle(StepData_StepModel)::DownCast(reader.WS()->Model());
    if (tp.IsNull() || model.IsNull())
        return ids;
    for (Standard_Integer i = 1; i <= tp->NbMapped(); ++i) {
        TopoDS_Shape s = TransferBRep::ShapeResult(tp, tp->Mapped(i));
        if (!s.IsNull() && s.ShapeType() == TopAbs_FACE)
            ids[s.TShape().get()] = model->IdentLabel(tp->Mapped(i));
    }
    return ids;
}

static long count_faces(const char *path, double *area)
{
    long faces = -1;
    *area = 0;
    try {
        TopoDS_Shape shape;
        if (read_shape(path, &shape)) {
            faces = 0;
            for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) {
                ++faces;
                *area += face_area(ex.Current());
            }
        }
    } catch (const Standard_Failure &) {
        faces = -1;
    }
    return faces;
}

static int print_faces(const char *path)
{
    try {
        STEPControl_Reader reader;
        TopoDS_Shape shape;
        if (!read_shape(reader, path, &shape))
            return 1;
        const std::map<const TopoDS_TShape *, int> ids = face_ids(reader);
        long i = 0;
        for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next(), ++i) {
            const TopoDS_Face &face = TopoDS::Face(ex.Current());
            long wires = 0;
            for (TopExp_Explorer w(face, TopAbs_WIRE); w.More(); w.Next())
                ++wires;
            auto id = ids.find(face.TShape().get());
            std::printf("%ld\t%d\t%ld\t%.9g\t#%d\n", i, (int)BRepAdaptor_Surface(face).GetType(), wires,
                        face_area(face), id == ids.end() ? -1 : id->second);
        }
        return 0;
    } catch (const Standard_Failure &) {
        return 1;
    }
}

static int write_stl(const char *out, double deflection, const char *path)
{
    try {
        TopoDS_Shape shape;
        if (!read_shape(path, &shape))
            return 1;
        BRepMesh_IncrementalMesh mesh(shape, deflection, Standard_False, 0.05);
        StlAPI_Writer writer;
        writer.ASCIIMode() = Standard_False;
        return writer.Write(shape, out) ? 0 : 1;
    } catch (const Standard_Failure &) {
        return 1;
    }
}

int main(int argc, char **argv)
{
    if (argc == 3 && std::strcmp(argv[1], "--faces") == 0)
        return print_faces(argv[2]);
    if (argc == 5 && std::strcmp(argv[1], "--stl") == 0)
        return write_stl(argv[2], std::atof(argv[3]), argv[4]);
    for (int i = 1; i < argc; ++i) {
        int fd[2];
        long faces = -1;
        double area = 0;
        if (pipe(fd) == 0) {
            std::fflush(stdout);
            pid_t pid = fork();
            if (pid == 0) {
                close(fd[0]);
                struct {
                    long n;
                    double area;
                } res;
                res.n = count_faces(argv[i], &res.area);
                ssize_t w = write(fd[1], &res, sizeof res);
                _exit(w == (ssize_t)sizeof res ? 0 : 1);
            }
            close(fd[1]);
            struct {
                long n;
                double area;
            } res;
            if (pid > 0 && read(fd[0], &res, sizeof res) == (ssize_t)sizeof res)
                faces = res.n, area = res.area;
            close(fd[0]);
            if (pid > 0)
                waitpid(pid, nullptr, 0);
        }
        if (faces < 0)
            std::printf("%s\tFAIL\n", argv[i]);
        else
            std::printf("%s\t%ld\t%.9g\n", argv[i], faces, area);
        std::fflush(stdout);
    }
    return 0;
}
