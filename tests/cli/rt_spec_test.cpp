// The --beam, --sphere and --beam-style specifications: values as written, every bad key and
// value refused by name.
#include <gtest/gtest.h>

#include "cli/rt_spec.h"

namespace rvx {
namespace {

TEST(BeamSpec, AllKeys) {
  auto m = parse_beam_spec("gantry=270,collimator=15,couch=350,iso=1.5,-2,30,jaws=-40,45,-35,30,sad=800,"
                           "color=#ff0080,name=Lateral left,position=FFS,surface=off,highlight=on,opacity=0.4,tint=0.6",
                           3);
  ASSERT_TRUE(m) << m.error();
  const Beam& b = m->beam;
  EXPECT_EQ(b.number, 3);
  EXPECT_EQ(b.name, "Lateral left");
  EXPECT_EQ(b.sad_mm, 800.0);
  EXPECT_EQ(b.patient_position, PatientPosition::ffs);
  ASSERT_EQ(b.control_points.size(), 1u);
  const BeamControlPoint& cp = b.control_points[0];
  EXPECT_EQ(cp.gantry_deg, 270.0);
  EXPECT_EQ(cp.collimator_deg, 15.0);
  EXPECT_EQ(cp.couch_deg, 350.0);
  EXPECT_EQ(cp.isocenter_mm, glm::dvec3(1.5, -2, 30));
  EXPECT_EQ(cp.x1_mm, -40.0);
  EXPECT_EQ(cp.x2_mm, 45.0);
  EXPECT_EQ(cp.y1_mm, -35.0);
  EXPECT_EQ(cp.y2_mm, 30.0);
  EXPECT_EQ(*m->style.color, glm::vec3(1.f, 0.f, 128.f / 255.f));
  EXPECT_EQ(*m->style.surface, false);
  EXPECT_EQ(*m->style.highlight, true);
  EXPECT_FLOAT_EQ(*m->style.surface_opacity, 0.4f);
  EXPECT_FLOAT_EQ(*m->style.tint_strength, 0.6f);
}

TEST(BeamSpec, DefaultsAndRefusals) {
  auto m = parse_beam_spec("gantry=90,iso=0,0,0,jaws=-5,5,-5,5", 1);
  ASSERT_TRUE(m) << m.error();
  EXPECT_EQ(m->beam.control_points[0].collimator_deg, 0.0);
  EXPECT_EQ(m->beam.sad_mm, 1000.0);
  EXPECT_EQ(m->beam.name, "beam 1");
  EXPECT_FALSE(m->style.color);
  auto error = [](const std::string& spec) {
    auto r = parse_beam_spec(spec, 1);
    return r ? std::string() : r.error();
  };
  EXPECT_EQ(error("iso=0,0,0,jaws=-5,5,-5,5"), "gantry: required");
  EXPECT_EQ(error("gantry=x,iso=0,0,0,jaws=-5,5,-5,5"), "gantry: expected a number, got 'x'");
  EXPECT_EQ(error("gantry=inf,iso=0,0,0,jaws=-5,5,-5,5"), "gantry: expected a number, got 'inf'");
  EXPECT_EQ(error("gantry=0,gantry=1,iso=0,0,0,jaws=-5,5,-5,5"), "gantry: given twice");
  EXPECT_EQ(error("gantry=0,iso=0,0,0,jaws=-5,5,-5"), "jaws: expected 4 numbers x1,x2,y1,y2, got 3");
  EXPECT_EQ(error("gantry=0,iso=0,0,0,jaws=-5,5,-5,5,surface=maybe"), "surface: expected on or off, got 'maybe'");
  EXPECT_EQ(error("gantry=0,iso=0,0,0,jaws=-5,5,-5,5,opacity=-1"), "opacity: expected a value in 0..1, got -1");
  EXPECT_EQ(error("gantry=0,iso=0,0,0,jaws=-5,5,-5,5,color=green"), "color: expected #RRGGBB, got 'green'");
  EXPECT_EQ(error("gantry=0,iso=0,0,0,jaws=-5,5,-5,5,position=SITTING"),
            "position: expected HFS, HFP, FFS, FFP, HFDR, HFDL, FFDR or FFDL, got 'SITTING'");
  EXPECT_NE(error("gantry=0,iso=0,0,0,jaws=-5,5,-5,5,mlc=1").find("mlc: unknown key"), std::string::npos);
  EXPECT_EQ(error("90,iso=0,0,0"), "expected key=value, got '90'");
}

TEST(SphereSpec, ValuesAndRefusals) {
  auto t = parse_sphere_spec("center=18,10,28,radius=13,color=#ff0000,opacity=0.5");
  ASSERT_TRUE(t) << t.error();
  EXPECT_EQ(t->center_mm, glm::dvec3(18, 10, 28));
  EXPECT_EQ(t->radius_mm, 13.0);
  EXPECT_EQ(*t->color, glm::vec3(1, 0, 0));
  EXPECT_FLOAT_EQ(*t->opacity, 0.5f);
  EXPECT_FALSE(parse_sphere_spec("center=1,2,3,radius=4")->color);
  EXPECT_EQ(parse_sphere_spec("center=1,2,3").error(), "radius: required");
  EXPECT_EQ(parse_sphere_spec("center=1,2,3,radius=4,opacity=3").error(), "opacity: expected a value in 0..1, got 3");
}

TEST(BeamStyleSpec, EveryBeamOrOne) {
  auto all = parse_beam_style("tint=0.5,surface=off");
  ASSERT_TRUE(all) << all.error();
  EXPECT_EQ(all->first, "");
  EXPECT_FLOAT_EQ(*all->second.tint_strength, 0.5f);
  EXPECT_EQ(*all->second.surface, false);
  auto one = parse_beam_style("AP field:color=#0000ff");
  ASSERT_TRUE(one) << one.error();
  EXPECT_EQ(one->first, "AP field");
  EXPECT_EQ(*one->second.color, glm::vec3(0, 0, 1));
  EXPECT_FALSE(parse_beam_style(":tint=0.2"));
  EXPECT_NE(parse_beam_style("gantry=3").error().find("gantry: unknown key"), std::string::npos);
}

}  // namespace
}  // namespace rvx
