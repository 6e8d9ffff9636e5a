/* STEP import (src/io/step*.c) on small hand-written AP214 files whose geometry is known in
 * closed form: a cylinder band of radius 2 and height 3 bounded by two circles, once with the
 * seam edge every exporter writes and once without it (two loops that wind around the
 * cylinder), a part placed twice by an assembly, in inches, with a colour. Checks: the surface
 * is exactly the cylinder (rational NURBS evaluated against the radius), the trim loops keep
 * exactly the points with 0 < z < 3 (even-odd rule over the sampled loops, checked on a grid
 * against the closed form), the assembly gives each placement its transform and product name,
 * units and colours arrive, and broken references fail naming the #id and line. The same band
 * with the PCURVEs of its edges is trimmed by them (none projected), and the map from STEP's
 * angles to a NURBS circle's parameter is checked against cos/sin. */
#include "support/face_area.h"
#include "support/test_util.h"

#include "io/step.h"
#include "io/step_import.h"
#include "math/nurbs_conic.h"
#include "model/model.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char *header = "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION((''),'2;1');\n"
                            "FILE_NAME('t.stp','',(''),(''),'','','');\nFILE_SCHEMA(('AUTOMOTIVE_DESIGN'));\n"
                            "ENDSEC;\nDATA;\n";

/* The cylinder x^2 + y^2 = 4, 0 <= z <= 3, as a face #40 of shell #50; seam: with the seam edge
 * (one loop) or without (two loops). Units: #90 length unit (mm or inch). */
static void cylinder_part(char *out, size_t cap, int seam, int inch)
{
    const char *common =
        "#1=CARTESIAN_POINT('',(0.,0.,0.));\n#2=DIRECTION('',(0.,0.,1.));\n#3=DIRECTION('',(1.,0.,0.));\n"
        "#4=AXIS2_PLACEMENT_3D('',#1,#2,#3);\n#5=CYLINDRICAL_SURFACE('',#4,2.);\n"
        "#6=CARTESIAN_POINT('',(2.,0.,0.));\n#7=CARTESIAN_POINT('',(2.,0.,3.));\n"
        "#8=VERTEX_POINT('',#6);\n#9=VERTEX_POINT('',#7);\n"
        "#10=CIRCLE('',#4,2.);\n#11=CARTESIAN_POINT('',(0.,0.,3.));\n#12=AXIS2_PLACEMENT_3D('',#11,#2,#3);\n"
        "#13=CIRCLE('',#12,2.);\n#14=VECTOR('',#2,1.);\n#15=LINE('',#6,#14);\n"
        "#24=ORIENTED_EDGE('',*,*,#20,.T.);\n#25=ORIENTED_EDGE('',*,*,#23,.T.);\n"
        "#26=ORIENTED_EDGE('',*,*,#21,.F.);\n#27=ORIENTED_EDGE('',*,*,#23,.F.);\n";
    const char *one = "#30=EDGE_LOOP('',(#24,#25,#26,#27));\n#31=FACE_OUTER_BOUND('',#30,.T.);\n"
                      "#40=ADVANCED_FACE('',(#31),#5,.T.);\n";
    const char *two = "#30=EDGE_LOOP('',(#24));\n#31=FACE_BOUND('',#30,.T.);\n"
                      "#32=EDGE_LOOP('',(#26));\n#33=FACE_BOUND('',#32,.T.);\n"
                      "#40=ADVANCED_FACE('',(#31,#33),#5,.T.);\n";
    const char *units_mm = "#90=(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT(.MILLI.,.METRE.));\n";
    const char *units_in = "#89=(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT(.MILLI.,.METRE.));\n"
                           "#88=LENGTH_MEASURE_WITH_UNIT(LENGTH_MEASURE(25.4),#89);\n"
                           "#87=DIMENSIONAL_EXPONENTS(1.,0.,0.,0.,0.,0.,0.);\n"
                           "#90=(CONVERSION_BASED_UNIT('INCH',#88)LENGTH_UNIT()NAMED_UNIT(#87));\n";
    const char *rest = "#91=(NAMED_UNIT(*)PLANE_ANGLE_UNIT()SI_UNIT($,.RADIAN.));\n"
                       "#92=(GEOMETRIC_REPRESENTATION_CONTEXT(3)GLOBAL_UNIT_ASSIGNED_CONTEXT((#90,#91))"
                       "REPRESENTATION_CONTEXT('',''));\n"
                       "#50=OPEN_SHELL('',(#40));\n#51=SHELL_BASED_SURFACE_MODEL('',(#50));\n"
                       "#52=MANIFOLD_SURFACE_SHAPE_REPRESENTATION('',(#51,#4),#92);\n";
    /* seam 2: the seam loop with the PCURVEs exporters write (lines in STEP's (angle, height)
     * parameters of #5), wrapping the circles and the seam line. */
    const char *pcurves =
        "#100=CARTESIAN_POINT('',(0.,0.));\n#101=CARTESIAN_POINT('',(0.,3.));\n"
        "#102=CARTESIAN_POINT('',(6.28318530717959,0.));\n#103=DIRECTION('',(1.,0.));\n"
        "#104=DIRECTION('',(0.,1.));\n#105=VECTOR('',#103,1.);\n#106=VECTOR('',#104,1.);\n"
        "#107=LINE('',#100,#105);\n#108=LINE('',#101,#105);\n#109=LINE('',#100,#106);\n#110=LINE('',#102,#"
        "106);\n"
        "#111=(GEOMETRIC_REPRESENTATION_CONTEXT(2)PARAMETRIC_REPRESENTATION_CONTEXT()REPRESENTATION_CONTEXT('"
        "',''));\n"
        "#112=DEFINITIONAL_REPRESENTATION('',(#107),#111);\n#113=DEFINITIONAL_REPRESENTATION('',(#108),#111);"
        "\n"
        "#114=DEFINITIONAL_REPRESENTATION('',(#109),#111);\n#115=DEFINITIONAL_REPRESENTATION('',(#110),#111);"
        "\n"
        "#116=PCURVE('',#5,#112);\n#117=PCURVE('',#5,#113);\n#118=PCURVE('',#5,#114);\n#119=PCURVE('',#5,#"
        "115);\n"
        "#120=SURFACE_CURVE('',#10,(#116),.PCURVE_S1.);\n#121=SURFACE_CURVE('',#13,(#117),.PCURVE_S1.);\n"
        "#122=SEAM_CURVE('',#15,(#118,#119),.PCURVE_S1.);\n"
        "#20=EDGE_CURVE('',#8,#8,#120,.T.);\n#21=EDGE_CURVE('',#9,#9,#121,.T.);\n"
        "#23=EDGE_CURVE('',#8,#9,#122,.T.);\n";
    const char *edges = "#20=EDGE_CURVE('',#8,#8,#10,.T.);\n#21=EDGE_CURVE('',#9,#9,#13,.T.);\n"
                        "#22=SEAM_CURVE('',#15,(#5,#5),.CURVE_3D.);\n#23=EDGE_CURVE('',#8,#9,#22,.T.);\n";
    snprintf(out, cap, "%s%s%s%s%s", common, seam == 2 ? pcurves : edges, seam ? one : two,
             inch ? units_in : units_mm, rest);
}

static char *write_file(const char *data)
{
    static char path[64];
    snprintf(path, sizeof path, "/tmp/sc_step_test_%d.stp", (int)getpid());
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fprintf(f, "%s%sENDSEC;\nEND-ISO-10303-21;\n", header, data);
    fclose(f);
    return path;
}

/* Imports data (written as a file) into *m, which must succeed; the reader's error is printed
 * otherwise. */
static void read_ok(const char *data, const sc_step_options *opt, sc_model *m)
{
    char *path = write_file(data);
    sc_error err = {0};
    sc_status st = sc_step_read(path, opt, m, &err);
    if (st != SC_OK)
        print_message("%s:%d: %s\n", err.file, err.line, err.message);
    unlink(path);
    assert_int_equal(st, SC_OK);
}

/* Even-odd rule over the loops, each sampled into a polyline (256 points per curve). */
static int inside(const sc_face *f, double u, double v)
{
    int crossings = 0;
    for (int i = 0; i < f->n_loops; ++i)
        for (int j = 0; j < f->loops[i].n_curves; ++j) {
            const sc_nurbs_curve *c = &f->loops[i].curves[j];
            double t0, t1, a[2], b[2];
            sc_nurbs_curve_domain(c, &t0, &t1);
            sc_nurbs_curve_eval(c, t0, a);
            for (int k = 1; k <= 256; ++k, a[0] = b[0], a[1] = b[1]) {
                sc_nurbs_curve_eval(c, t0 + (t1 - t0) * k / 256, b);
                if ((a[1] > v) != (b[1] > v) && u < a[0] + (v - a[1]) * (b[0] - a[0]) / (b[1] - a[1]))
                    crossings++;
            }
        }
    return crossings & 1;
}

/* The face is the band 0 < z < 3 of the cylinder of radius 2 (scaled by s). Grid points within
 * 1e-3 of the band's edges are not judged (sampled loops). */
static void check_band(const sc_face *f, double s)
{
    double u0, u1, v0, v1;
    sc_nurbs_surface_domain(&f->surface, &u0, &u1, &v0, &v1);
    int in = 0, out = 0;
    /* 81 rows: the domain reaches a little beyond the band, the first and last rows lie there. */
    for (int i = 0; i <= 40; ++i)
        for (int j = 0; j <= 80; ++j) {
            double u = u0 + (u1 - u0) * (i + 0.5) / 41, v = v0 + (v1 - v0) * (j + 0.5) / 81, p[3];
            sc_nurbs_surface_eval(&f->surface, u, v, p);
            assert_true(fabs(hypot(p[0], p[1]) - 2 * s) < 1e-12 * s);
            double z = p[2] / s;
            if (fabs(z) < 1e-3 || fabs(z - 3) < 1e-3)
                continue;
            int want = z > 0 && z < 3, got = inside(f, u, v);
            if (want != got)
                print_message("(u,v) = (%g, %g), z = %g: want %d got %d\n", u, v, z, want, got);
            assert_int_equal(got, want);
            in += want, out += !want;
        }
    assert_true(in > 100 && out > 0); /* the grid sees both sides */
}

static void test_cylinder(void **state)
{
    (void)state;
    char data[8192];
    for (int seam = 0; seam < 3; ++seam) {
        cylinder_part(data, sizeof data, seam, 0);
        char *path = write_file(data);
        sc_model m;
        sc_error err = {0};
        sc_step_stats stats = {0};
        sc_status st = sc_step_read(path, &(sc_step_options){.strict = 1, .stats = &stats}, &m, &err);
        if (st != SC_OK)
            print_message("%s:%d: %s\n", err.file, err.line, err.message);
        assert_int_equal(st, SC_OK);
        assert_int_equal(m.n_faces, 1);
        assert_int_equal(m.faces[0].entity, 40);
        assert_true(m.unit_mm == 1.0);
        print_message("seam %d: %d loops, %d file pcurves, %d projected\n", seam, m.faces[0].n_loops,
                      stats.file_pcurves, stats.projected_pcurves);
        /* With PCURVEs the four edge uses take them (no projection); without, all are projected. */
        assert_int_equal(stats.file_pcurves, seam == 2 ? 4 : 0);
        assert_int_equal(stats.projected_pcurves, seam == 2 ? 0 : (seam ? 4 : 2));
        check_band(&m.faces[0], 1.0);
        sc_model_free(&m);
        unlink(path);
    }
}

/* Two product definitions with the one shape (a part and its analysis version, as AP209 files
 * write them) are two objects, each named after its product, as OCCT's reader transfers them;
 * the first definition's shape stated a second time adds nothing. */
static void test_two_products_one_shape(void **state)
{
    (void)state;
    char part[8192], data[16384];
    cylinder_part(part, sizeof part, 1, 0);
    const char *products =
        "#100=APPLICATION_CONTEXT('');\n#101=PRODUCT_CONTEXT('',#100,'mechanical');\n"
        "#102=PRODUCT_DEFINITION_CONTEXT('',#100,'design');\n"
        "#110=PRODUCT('b','bracket','',(#101));\n#111=PRODUCT_DEFINITION_FORMATION('','',#110);\n"
        "#112=PRODUCT_DEFINITION('','',#111,#102);\n#113=PRODUCT_DEFINITION_SHAPE('','',#112);\n"
        "#114=SHAPE_DEFINITION_REPRESENTATION(#113,#52);\n"
        "#115=SHAPE_DEFINITION_REPRESENTATION(#113,#52);\n"
        "#120=PRODUCT('ba','bracket analysis','',(#101));\n"
        "#121=PRODUCT_DEFINITION_FORMATION('','',#120);\n"
        "#122=PRODUCT_DEFINITION('','',#121,#102);\n#123=PRODUCT_DEFINITION_SHAPE('','',#122);\n"
        "#124=SHAPE_DEFINITION_REPRESENTATION(#123,#52);\n";
    snprintf(data, sizeof data, "%s%s", part, products);
    sc_model m;
    read_ok(data, &(sc_step_options){.strict = 1}, &m);
    assert_int_equal(m.n_faces, 2);
    assert_int_equal(m.n_instances, 2);
    assert_string_equal(m.instances[0].name, "bracket");
    assert_string_equal(m.instances[1].name, "bracket analysis");
    for (int i = 0; i < 2; ++i) {
        assert_int_equal(m.instances[i].n_faces, 1);
        assert_int_equal(m.faces[m.instances[i].first_face].entity, 40);
    }
    sc_model_free(&m);
}

/* The part (#52) placed twice in an assembly (#200) at x + 10 and rotated 90 degrees about z
 * at y + 20, in inches, the face styled red. */
static void test_assembly_units_colour(void **state)
{
    (void)state;
    char part[8192], data[16384];
    cylinder_part(part, sizeof part, 1, 1);
    const char *assy =
        "#100=APPLICATION_CONTEXT('');\n#101=PRODUCT_CONTEXT('',#100,'mechanical');\n"
        "#102=PRODUCT_DEFINITION_CONTEXT('',#100,'design');\n"
        "#110=PRODUCT('asm','Assembly','',(#101));\n#111=PRODUCT_DEFINITION_FORMATION('','',#110);\n"
        "#112=PRODUCT_DEFINITION('','',#111,#102);\n#113=PRODUCT_DEFINITION_SHAPE('','',#112);\n"
        "#120=PRODUCT('tube','Tube "
        "\\X2\\00C4\\X0\\','',(#101));\n#121=PRODUCT_DEFINITION_FORMATION('','',#120);\n"
        "#122=PRODUCT_DEFINITION('','',#121,#102);\n#123=PRODUCT_DEFINITION_SHAPE('','',#122);\n"
        "#124=SHAPE_DEFINITION_REPRESENTATION(#123,#130);\n#130=SHAPE_REPRESENTATION('',(#4),#92);\n"
        "#131=SHAPE_REPRESENTATION_RELATIONSHIP('','',#130,#52);\n"
        "#200=SHAPE_REPRESENTATION('',(#4,#201,#205),#92);\n#114=SHAPE_DEFINITION_REPRESENTATION(#113,#200);"
        "\n"
        "#210=CARTESIAN_POINT('',(10.,0.,0.));\n#201=AXIS2_PLACEMENT_3D('',#210,#2,#3);\n"
        "#211=CARTESIAN_POINT('',(0.,20.,0.));\n#212=DIRECTION('',(0.,1.,0.));\n"
        "#205=AXIS2_PLACEMENT_3D('',#211,#2,#212);\n"
        "#220=NEXT_ASSEMBLY_USAGE_OCCURRENCE('1','a','',#112,#122,$);\n#221=PRODUCT_DEFINITION_SHAPE('','',#"
        "220);\n"
        "#222=ITEM_DEFINED_TRANSFORMATION('','',#4,#201);\n"
        "#223=(REPRESENTATION_RELATIONSHIP('','',#130,#200)REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION(#"
        "222)"
        "SHAPE_REPRESENTATION_RELATIONSHIP());\n#224=CONTEXT_DEPENDENT_SHAPE_REPRESENTATION(#223,#221);\n"
        "#230=NEXT_ASSEMBLY_USAGE_OCCURRENCE('2','b','',#112,#122,$);\n#231=PRODUCT_DEFINITION_SHAPE('','',#"
        "230);\n"
        "#232=ITEM_DEFINED_TRANSFORMATION('','',#4,#205);\n"
        "#233=(REPRESENTATION_RELATIONSHIP('','',#130,#200)REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION(#"
        "232)"
        "SHAPE_REPRESENTATION_RELATIONSHIP());\n#234=CONTEXT_DEPENDENT_SHAPE_REPRESENTATION(#233,#231);\n"
        "#300=COLOUR_RGB('',1.,0.,0.);\n#301=FILL_AREA_STYLE_COLOUR('',#300);\n#302=FILL_AREA_STYLE('',(#301)"
        ");\n"
        "#303=SURFACE_STYLE_FILL_AREA(#302);\n#304=SURFACE_SIDE_STYLE('',(#303));\n"
        "#305=SURFACE_STYLE_USAGE(.BOTH.,#304);\n#306=PRESENTATION_STYLE_ASSIGNMENT((#305));\n"
        "#307=STYLED_ITEM('',(#306),#40);\n";
    snprintf(data, sizeof data, "%s%s", part, assy);
    sc_model m;
    read_ok(data, &(sc_step_options){.strict = 1}, &m);
    assert_true(fabs(m.unit_mm - 25.4) < 1e-12);
    assert_int_equal(m.n_faces, 2);
    /* The root (assembly, no faces of its own) and the two placements of the tube. */
    assert_int_equal(m.n_instances, 3);
    int placed = 0;
    for (int i = 0; i < m.n_instances; ++i) {
        const sc_model_instance *in = &m.instances[i];
        if (in->n_faces == 0)
            continue;
        placed++;
        assert_string_equal(in->name, "Tube \xC3\x84");
        assert_int_equal(in->parent, 0);
        const sc_face *f = &m.faces[in->first_face];
        assert_true(f->has_color && f->color[0] == 1 && f->color[1] == 0 && f->color[2] == 0);
        /* Every surface point is at distance 2 from the placed axis (x0, y0). */
        double x0 = in->transform[3], y0 = in->transform[7], p[3];
        assert_true((x0 == 10 && y0 == 0) || (x0 == 0 && y0 == 20));
        for (int k = 0; k < 16; ++k) {
            double u0, u1, v0, v1;
            sc_nurbs_surface_domain(&f->surface, &u0, &u1, &v0, &v1);
            sc_nurbs_surface_eval(&f->surface, u0 + (u1 - u0) * k / 15, v0 + (v1 - v0) * (k % 5) / 4, p);
            assert_true(fabs(hypot(p[0] - x0, p[1] - y0) - 2) < 1e-12);
        }
        if (y0 == 20) /* x axis of the placement is y: the part's x maps to y */
            assert_true(fabs(in->transform[4] - 1) < 1e-15 && fabs(in->transform[0]) < 1e-15);
    }
    assert_int_equal(placed, 2);
    sc_model_free(&m);
}

/* A planar face 10 x 0.001 mm, narrower than the trim tolerance (5e-3 here, as bug27453's
 * slivers): it keeps its short sides and its area (built at a tenth of its width). Beside it a
 * face whose surface the file does not define is skipped, and the model lists it by #id (what
 * `info` reports). */
static void test_sliver_and_skip(void **state)
{
    (void)state;
    const char *data =
        "#1=CARTESIAN_POINT('',(0.,0.,0.));\n#2=CARTESIAN_POINT('',(10.,0.,0.));\n"
        "#3=CARTESIAN_POINT('',(10.,0.001,0.));\n#4=CARTESIAN_POINT('',(0.,0.001,0.));\n"
        "#5=VERTEX_POINT('',#1);\n#6=VERTEX_POINT('',#2);\n#7=VERTEX_POINT('',#3);\n#8=VERTEX_POINT('',#4);\n"
        "#9=DIRECTION('',(1.,0.,0.));\n#10=DIRECTION('',(0.,1.,0.));\n#11=VECTOR('',#9,1.);\n"
        "#12=VECTOR('',#10,1.);\n#13=LINE('',#1,#11);\n#14=LINE('',#2,#12);\n#15=LINE('',#4,#11);\n"
        "#16=LINE('',#1,#12);\n#17=EDGE_CURVE('',#5,#6,#13,.T.);\n#18=EDGE_CURVE('',#6,#7,#14,.T.);\n"
        "#19=EDGE_CURVE('',#8,#7,#15,.T.);\n#20=EDGE_CURVE('',#5,#8,#16,.T.);\n"
        "#21=ORIENTED_EDGE('',*,*,#17,.T.);\n#22=ORIENTED_EDGE('',*,*,#18,.T.);\n"
        "#23=ORIENTED_EDGE('',*,*,#19,.F.);\n#24=ORIENTED_EDGE('',*,*,#20,.F.);\n"
        "#25=EDGE_LOOP('',(#21,#22,#23,#24));\n#26=FACE_OUTER_BOUND('',#25,.T.);\n"
        "#27=DIRECTION('',(0.,0.,1.));\n#28=AXIS2_PLACEMENT_3D('',#1,#27,#9);\n#29=PLANE('',#28);\n"
        "#30=ADVANCED_FACE('',(#26),#29,.T.);\n#31=ADVANCED_FACE('',(#26),#7777,.T.);\n"
        "#32=OPEN_SHELL('',(#30,#31));\n#33=SHELL_BASED_SURFACE_MODEL('',(#32));\n";
    sc_model m;
    sc_step_stats stats = {0};
    read_ok(data, &(sc_step_options){.trim_tolerance = 5e-3, .stats = &stats}, &m);
    assert_int_equal(m.n_faces, 1);
    int inside = 0;
    double area = sc_test_face_area(&m.faces[0], 24, &inside);
    print_message("sliver area %.6g (10 x 0.001 = 0.01)\n", area);
    assert_true(fabs(area - 0.01) <= 1e-3 * 0.01);
    assert_int_equal(stats.skipped_faces, 1);
    assert_int_equal(m.n_skipped, 1);
    assert_int_equal(m.skipped[0].entity, 31);
    assert_int_equal(m.skipped[0].faces, 1);
    assert_non_null(strstr(m.skipped[0].why.message, "#7777"));
    sc_model_free(&m);
}

/* A CURVE_BOUNDED_SURFACE in a geometric set: the octant x, y, z > 0 of the sphere of radius 2
 * (area 4 pi 2^2 / 8 = 2 pi), bounded by the equator's quarter and two meridian quarters, as
 * bm2_pe_t4-B.stp writes it: one meridian is TRIMMED_CURVE(circle, pi/2, 0, .F.) (from the pole
 * down: the quarter arc, not the other three quarters), and the parameter curves give the
 * latitude a turn too high (2 pi .. 5 pi/2, outside the sphere's -pi/2 .. pi/2), so they miss
 * the sphere and the 3D curves are projected instead. */
static void test_curve_bounded_octant(void **state)
{
    (void)state;
    const char *data =
        "#1=CARTESIAN_POINT('',(0.,0.,0.));\n#2=DIRECTION('',(0.,0.,1.));\n#3=DIRECTION('',(1.,0.,0.));\n"
        "#4=DIRECTION('',(0.,1.,0.));\n#5=DIRECTION('',(0.,-1.,0.));\n"
        "#6=AXIS2_PLACEMENT_3D('',#1,#2,#3);\n#7=SPHERICAL_SURFACE('',#6,2.);\n"
        "#10=CIRCLE('',#6,2.);\n#11=TRIMMED_CURVE('',#10,(PARAMETER_VALUE(0.)),(PARAMETER_VALUE(1."
        "5707963267949)),"
        ".T.,.PARAMETER.);\n"
        "#12=AXIS2_PLACEMENT_3D('',#1,#3,#4);\n#13=CIRCLE('',#12,2.);\n"
        "#14=TRIMMED_CURVE('',#13,(PARAMETER_VALUE(1.5707963267949)),(PARAMETER_VALUE(0.)),.F.,.PARAMETER.);"
        "\n"
        "#15=AXIS2_PLACEMENT_3D('',#1,#5,#3);\n#16=CIRCLE('',#15,2.);\n"
        "#17=TRIMMED_CURVE('',#16,(PARAMETER_VALUE(0.)),(PARAMETER_VALUE(1.5707963267949)),.T.,.PARAMETER.);"
        "\n"
        "#20=(GEOMETRIC_REPRESENTATION_CONTEXT(2)PARAMETRIC_REPRESENTATION_CONTEXT()REPRESENTATION_CONTEXT(''"
        ",''));"
        "\n"
        "#21=DIRECTION('',(1.,0.));\n#22=DIRECTION('',(0.,1.));\n#23=DIRECTION('',(0.,-1.));\n"
        "#24=VECTOR('',#21,1.5707963267949);\n#25=VECTOR('',#22,1.5707963267949);\n"
        "#26=VECTOR('',#23,1.5707963267949);\n"
        "#27=CARTESIAN_POINT('',(0.,6.28318530717959));\n#28=CARTESIAN_POINT('',(1.5707963267949,6."
        "28318530717959));"
        "\n#29=CARTESIAN_POINT('',(0.,7.85398163397448));\n"
        "#30=LINE('',#27,#24);\n#31=LINE('',#28,#25);\n#32=LINE('',#29,#26);\n"
        "#33=TRIMMED_CURVE('',#30,(PARAMETER_VALUE(0.)),(PARAMETER_VALUE(1.)),.T.,.PARAMETER.);\n"
        "#34=TRIMMED_CURVE('',#31,(PARAMETER_VALUE(0.)),(PARAMETER_VALUE(1.)),.T.,.PARAMETER.);\n"
        "#35=TRIMMED_CURVE('',#32,(PARAMETER_VALUE(0.)),(PARAMETER_VALUE(1.)),.T.,.PARAMETER.);\n"
        "#36=DEFINITIONAL_REPRESENTATION('',(#33),#20);\n#37=DEFINITIONAL_REPRESENTATION('',(#34),#20);\n"
        "#38=DEFINITIONAL_REPRESENTATION('',(#35),#20);\n"
        "#39=PCURVE('',#7,#36);\n#40=PCURVE('',#7,#37);\n#41=PCURVE('',#7,#38);\n"
        "#42=SURFACE_CURVE('',#11,(#39),.PCURVE_S1.);\n#43=SURFACE_CURVE('',#14,(#40),.PCURVE_S1.);\n"
        "#44=SURFACE_CURVE('',#17,(#41),.PCURVE_S1.);\n"
        "#45=COMPOSITE_CURVE_SEGMENT(.CONTINUOUS.,.T.,#42);\n#46=COMPOSITE_CURVE_SEGMENT(.CONTINUOUS.,.F.,#"
        "43);\n"
        "#47=COMPOSITE_CURVE_SEGMENT(.CONTINUOUS.,.F.,#44);\n"
        "#48=OUTER_BOUNDARY_CURVE('',(#45,#46,#47),.F.);\n#49=CURVE_BOUNDED_SURFACE('',#7,(#48),.F.);\n"
        "#50=GEOMETRIC_SET('',(#49));\n#90=(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT(.MILLI.,.METRE.));\n"
        "#91=(NAMED_UNIT(*)PLANE_ANGLE_UNIT()SI_UNIT($,.RADIAN.));\n"
        "#92=(GEOMETRIC_REPRESENTATION_CONTEXT(3)GLOBAL_UNIT_ASSIGNED_CONTEXT((#90,#91))"
        "REPRESENTATION_CONTEXT('',''));\n"
        "#51=GEOMETRICALLY_BOUNDED_SURFACE_SHAPE_REPRESENTATION('',(#50),#92);\n";
    sc_model m;
    read_ok(data, NULL, &m);
    assert_int_equal(m.n_faces, 1);
    int in = 0;
    double area = sc_test_face_area(&m.faces[0], 160, &in);
    print_message("octant area %.6g (2 pi = %.6g)\n", area, 2 * 3.14159265358979);
    assert_true(fabs(area - 2 * 3.14159265358979) <= 1e-2 * 2 * 3.14159265358979);
    sc_model_free(&m);
}

static void test_errors(void **state)
{
    (void)state;
    char data[8192];
    cylinder_part(data, sizeof data, 1, 0);
    /* The face's surface points to an undefined instance. */
    char *at = strstr(data, "(#31),#5,.T.)"), broken[8300];
    assert_non_null(at);
    snprintf(broken, sizeof broken, "%.*s(#31),#7777,.T.)%s", (int)(at - data), data,
             at + strlen("(#31),#5,.T.)"));
    char *path = write_file(broken);
    sc_model m;
    sc_error err = {0};
    assert_int_equal(sc_step_read(path, &(sc_step_options){.strict = 1}, &m, &err), SC_ERR_PARSE);
    print_message("%s:%d: %s (entity %d)\n", err.file, err.line, err.message, err.entity);
    assert_int_equal(err.entity, 40);
    assert_true(err.line > 7);
    assert_non_null(strstr(err.message, "#7777"));
    sc_model_free(&m);
    /* Not strict: the only face is skipped, so nothing imports: still an error naming it. */
    assert_int_equal(sc_step_read(path, NULL, &m, &err), SC_ERR_PARSE);
    assert_int_equal(err.entity, 40);
    sc_model_free(&m);
    unlink(path);
    /* A knot vector that decreases. */
    const char *bad = "#1=CARTESIAN_POINT('',(0.,0.,0.));\n#2=CARTESIAN_POINT('',(1.,0.,0.));\n"
                      "#3=B_SPLINE_CURVE_WITH_KNOTS('',1,(#1,#2),.UNSPECIFIED.,.F.,.F.,(2,2),(1.,0.),"
                      ".UNSPECIFIED.);\n#4=VERTEX_POINT('',#1);\n#5=VERTEX_POINT('',#2);\n"
                      "#6=EDGE_CURVE('',#4,#5,#3,.T.);\n#7=ORIENTED_EDGE('',*,*,#6,.T.);\n"
                      "#8=EDGE_LOOP('',(#7));\n#9=FACE_BOUND('',#8,.T.);\n#10=DIRECTION('',(0.,0.,1.));\n"
                      "#11=AXIS2_PLACEMENT_3D('',#1,#10,$);\n#12=PLANE('',#11);\n"
                      "#13=ADVANCED_FACE('',(#9),#12,.T.);\n#14=OPEN_SHELL('',(#13));\n"
                      "#15=SHELL_BASED_SURFACE_MODEL('',(#14));\n";
    path = write_file(bad);
    assert_int_equal(sc_step_read(path, &(sc_step_options){.strict = 1}, &m, &err), SC_ERR_INVALID);
    print_message("%s:%d: %s\n", err.file, err.line, err.message);
    assert_int_equal(err.entity, 3);
    assert_non_null(strstr(err.message, "decreases"));
    sc_model_free(&m);
    unlink(path);
}

/* step_uv_map_apply against the closed form: an angle mapped onto sc_nurbs_arc's parameter
 * gives the point at that angle, for the four quarter arcs of a cylinder's u (also one turn
 * over: the periodic continuation) and the two of a sphere's latitude from -pi/2, in radians
 * and in degrees (a file's plane-angle unit). */
static void test_arc_map(void **state)
{
    (void)state;
    const double pi = 3.14159265358979323846, o[3] = {0, 0, 0}, x[3] = {1, 0, 0}, y[3] = {0, 1, 0};
    for (int sphere = 0; sphere < 2; ++sphere)
        for (int deg = 0; deg < 2; ++deg) {
            double a0 = sphere ? -0.5 * pi : 0, a1 = sphere ? 0.5 * pi : 2 * pi, scale = deg ? pi / 180 : 1;
            sc_nurbs_curve arc;
            assert_int_equal(sc_nurbs_arc(o, x, y, 1, 1, a0, a1, &arc, NULL), SC_OK);
            step_uv_map m = {.arc = {0, 1}, .a0 = {0, a0}, .step = {0, 0.5 * pi}, .scale = {1, scale}};
            double worst = 0, prev = -INFINITY;
            for (int i = 0; i <= 1000; ++i) {
                double a = a0 + (a1 - a0) * i / 1000, file[2] = {0.25, a / scale}, uv[2], p[3];
                step_uv_map_apply(&m, file, uv);
                assert_true(uv[0] == 0.25 && uv[1] > prev); /* the other direction untouched; monotone */
                prev = uv[1];
                sc_nurbs_curve_eval(&arc, uv[1], p);
                worst = fmax(worst, hypot(p[0] - cos(a), p[1] - sin(a)));
                if (!sphere) {
                    double over[2] = {0.25, (a + 2 * pi) / scale}, uv2[2];
                    step_uv_map_apply(&m, over, uv2);
                    assert_true(fabs(uv2[1] - (uv[1] + 2 * pi)) < 1e-12);
                }
            }
            print_message("arc map (sphere %d, degrees %d): max error %.3g\n", sphere, deg, worst);
            assert_true(worst < 1e-12);
            sc_nurbs_curve_free(&arc);
        }
}

/* PARABOLA and HYPERBOLA pieces (math/nurbs_conic.h) against the closed form, in a tilted
 * frame: every point of the hyperbola satisfies (x/a)^2 - (y/b)^2 = 1 on the branch x > 0, the
 * segment ends (knots) are at STEP's parameter and y grows along the piece; the parabola is the
 * polynomial itself at every parameter. */
static void test_open_conics(void **state)
{
    (void)state;
    const double o[3] = {1, -2, 0.5}, ex[3] = {0.6, 0.8, 0}, ey[3] = {0, 0, 1};
    sc_nurbs_curve c;
    assert_int_equal(sc_nurbs_parabola(o, ex, ey, 0.3, -1.2, 2, &c), SC_OK);
    double worst = 0;
    for (int i = 0; i <= 500; ++i) {
        double t = -1.2 + 3.2 * i / 500, p[3];
        sc_nurbs_curve_eval(&c, t, p);
        for (int k = 0; k < 3; ++k)
            worst = fmax(worst, fabs(p[k] - (o[k] + 0.3 * t * t * ex[k] + 0.6 * t * ey[k])));
    }
    sc_nurbs_curve_free(&c);
    print_message("parabola: max error %.3g\n", worst);
    assert_true(worst < 1e-13);

    const double a = 2, b = 0.5, t0 = -1.7, t1 = 2.4;
    assert_int_equal(sc_nurbs_hyperbola(o, ex, ey, a, b, t0, t1, &c), SC_OK);
    assert_int_equal(c.n_ctrl, 2 * 5 + 1); /* segments of at most 1 in t */
    double on = 0, at_knots = 0, prev = -INFINITY;
    for (int i = 0; i <= 1000; ++i) {
        double s = t0 + (t1 - t0) * i / 1000, p[3];
        sc_nurbs_curve_eval(&c, s, p);
        double d[3] = {p[0] - o[0], p[1] - o[1], p[2] - o[2]};
        double x = d[0] * ex[0] + d[1] * ex[1] + d[2] * ex[2], y = d[2];
        assert_true(x > 0 && y > prev);
        prev = y;
        on = fmax(on, fabs((x / a) * (x / a) - (y / b) * (y / b) - 1));
    }
    for (int k = 2; k <= c.n_ctrl + 1; k += 2) {
        double t = c.knots[k], p[3];
        sc_nurbs_curve_eval(&c, t, p);
        for (int j = 0; j < 3; ++j)
            at_knots = fmax(at_knots, fabs(p[j] - (o[j] + a * cosh(t) * ex[j] + b * sinh(t) * ey[j])));
    }
    sc_nurbs_curve_free(&c);
    print_message("hyperbola: implicit residual %.3g, error at the knots %.3g\n", on, at_knots);
    assert_true(on < 1e-12 && at_knots < 1e-13);
    assert_int_equal(sc_nurbs_hyperbola(o, ex, ey, a, b, 1, 1, &c), SC_ERR_INVALID);
    assert_int_equal(sc_nurbs_parabola(o, ex, ey, 0.3, NAN, 1, &c), SC_ERR_INVALID);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cylinder),
        cmocka_unit_test(test_arc_map),
        cmocka_unit_test(test_open_conics),
        cmocka_unit_test(test_assembly_units_colour),
        cmocka_unit_test(test_two_products_one_shape),
        cmocka_unit_test(test_sliver_and_skip),
        cmocka_unit_test(test_curve_bounded_octant),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
