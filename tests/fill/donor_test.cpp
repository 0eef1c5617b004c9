// Filling from donor clouds (issue 6): the only place whose relief matches the hole's context is
// on a donor, in another pose; the fill must find it there and reproduce the relief.
#include "scanmend/fill/donors.h"

#include <cmath>

#include <gtest/gtest.h>

#include "fill_scenes.h"
#include "scanmend/core/error.h"
#include "support/fixtures.h"

namespace scanmend {
namespace {

using test::relief;

const Eigen::Vector2f kHole(26.f, 27.f);  // on the relief's elongated bump (26 ≡ 6, 27 ≡ 7 mod 20)

// The input: the relief only around the hole (full within 11 of it, fading out by 15), flat
// elsewhere, so that the input holds no second copy of the hole's context.
float lone_motif(float x, float y) {
  const float d = std::hypot(x - kHole.x(), y - kHole.y());
  const float w = d < 11.f   ? 1.f
                  : d > 15.f ? 0.f
                             : 0.5f * (1 + std::cos(3.14159265f * (d - 11.f) / 4.f));
  return w * relief(x, y);
}

// The donor: the repeated relief, turned 90° about z and moved far away (another pose).
PointCloud posed_relief_donor() {
  PointCloud d = test::sample_height_field(60, 60, 1.f, relief);
  const Eigen::Matrix3f R = Eigen::AngleAxisf(1.5707963f, Vec3f::UnitZ()).toRotationMatrix();
  for (std::size_t i = 0; i < d.size(); ++i) {
    d.positions[i] = R * d.positions[i] + Vec3f(300.f, -120.f, 40.f);
    d.normals[i] = R * d.normals[i];
  }
  return d;
}

test::Punched input_scene() {
  return test::punch(test::sample_height_field(56, 56, 1.f, lone_motif), {kHole}, 5.f, lone_motif);
}

TEST(Donors, OnlyTheDonorHoldsTheReliefAndTheFillReproducesIt) {
  const test::Punched p = input_scene();
  const PointCloud donor = posed_relief_donor();
  const Donor donors[] = {{"donor.ply", &donor}};

  const FillResult self = fill_holes(p.cloud, p.holes);
  DonorSources sources;
  const FillResult with = fill_holes_with_donors(p.cloud, p.holes, donors, {}, {}, &sources);
  ASSERT_EQ(with.holes.size(), 1u);
  ASSERT_GT(with.added.size(), 50u);
  ASSERT_TRUE(with.holes[0].geometry.used) << with.holes[0].reason;
  EXPECT_EQ(sources.source_of(with.holes[0].geometry.candidate.center_index).name, "donor.ply");

  const float e_self = test::rms_height_error(self.added, lone_motif);
  const float e_with = test::rms_height_error(with.added, lone_motif);
  std::cout << "RMS height error in the hole: input only " << e_self << ", with donor " << e_with
            << '\n';
  EXPECT_LT(e_with, 0.5f * e_self);
  EXPECT_LT(e_with, 0.15f);

  // The new points stay in the input's hole, not near the donor.
  for (const Vec3f& q : with.added.positions)
    EXPECT_LT(std::hypot(q.x() - kHole.x(), q.y() - kHole.y()), 7.f);

  // The report names the donor and gives the centre in the donor's own coordinates.
  const nlohmann::json j = donor_fill_report_to_json(with, sources);
  const auto& g = j["holes"][0]["geometry_patch"];
  EXPECT_EQ(g["source"], "donor.ply");
  const Vec3f own(g["center"][0].get<float>(), g["center"][1].get<float>(),
                  g["center"][2].get<float>());
  float nearest = 1e9f;
  for (const Vec3f& q : donor.positions)
    nearest = std::min(nearest, (q - own).norm());
  EXPECT_LT(nearest, 1e-3f);
  EXPECT_EQ(j["sources"].size(), 2u);
}

TEST(Donors, DonorOnlyTakesNoPatchFromTheInput) {
  // The input repeats the relief too, so without --donor-only either cloud may win.
  const test::Punched p =
      test::punch(test::sample_height_field(56, 56, 1.f, relief), {kHole}, 5.f, relief);
  const PointCloud donor = posed_relief_donor();
  const Donor donors[] = {{"donor.ply", &donor}};
  DonorSources sources;
  const FillResult r = fill_holes_with_donors(p.cloud, p.holes, donors, {},
                                              {.donor_only = true, .scale = 1.f}, &sources);
  ASSERT_EQ(r.holes.size(), 1u);
  ASSERT_FALSE(r.holes[0].top_geometry.empty());
  for (const Candidate& c : r.holes[0].top_geometry)
    EXPECT_GE(c.center_index, p.cloud.size()) << "a candidate from the input";
  EXPECT_LT(test::rms_height_error(r.added, relief), 0.15f);
}

TEST(Donors, MergedCloudKeepsTheInputFirstAndTheDonorsApart) {
  const test::Punched p = input_scene();
  PointCloud donor = posed_relief_donor();
  donor.normals.clear();  // estimated and oriented on the donor alone
  const Donor donors[] = {{"a.ply", &donor}, {"b.ply", &donor}};
  const DonorSources s =
      merge_donors(p.cloud, p.holes, donors, {.donor_only = false, .scale = 2.f});
  ASSERT_EQ(s.cloud.size(), p.cloud.size() + 2 * donor.size());
  ASSERT_EQ(s.ranges.size(), 3u);
  EXPECT_EQ(s.ranges[1].name, "a.ply");
  EXPECT_EQ(s.holes.oriented_normals.size(), s.cloud.size());
  for (Index i = 0; i < p.cloud.size(); ++i)
    ASSERT_EQ(s.cloud.positions[i], p.cloud.positions[i]);
  const float diag = bounding_box(p.cloud).diagonal().norm();
  const Eigen::AlignedBox3f in_box = bounding_box(p.cloud);
  int up = 0;
  for (Index i = Index(p.cloud.size()); i < s.cloud.size(); ++i) {
    EXPECT_GT(in_box.exteriorDistance(s.cloud.positions[i]), diag);
    up += s.holes.oriented_normals[i].z() > 0;
  }
  // One consistent orientation per donor (all up or all down).
  const int per = int(donor.size());
  EXPECT_TRUE(up == 0 || up == per || up == 2 * per) << up;
  // Back to the donor's own coordinates, scale 2 undone.
  const Index first_b = s.ranges[2].begin + 17;
  EXPECT_LT((s.own_position(first_b, s.cloud.positions[first_b]) - donor.positions[17]).norm(),
            1e-3f);
  EXPECT_EQ(s.source_of(first_b).name, "b.ply");
  // The donors' own scale: twice the extent.
  const Eigen::AlignedBox3f a_box = [&] {
    Eigen::AlignedBox3f b;
    for (Index i = s.ranges[1].begin; i < s.ranges[1].end; ++i)
      b.extend(s.cloud.positions[i]);
    return b;
  }();
  EXPECT_NEAR(a_box.diagonal().norm(), 2 * bounding_box(donor).diagonal().norm(), 1e-2f);
}

TEST(Donors, BadDonorsAreRefused) {
  const test::Punched p = input_scene();
  PointCloud tiny;
  tiny.positions = {Vec3f::Zero(), Vec3f::UnitX()};
  const Donor bad[] = {{"tiny.ply", &tiny}};
  try {
    merge_donors(p.cloud, p.holes, bad);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tiny.ply"), std::string::npos) << e.what();
  }
  const Donor null_cloud[] = {{"x.ply", nullptr}};
  EXPECT_THROW(merge_donors(p.cloud, p.holes, null_cloud), PreconditionError);
  const PointCloud donor = posed_relief_donor();
  const Donor ok[] = {{"d.ply", &donor}};
  EXPECT_THROW(merge_donors(p.cloud, p.holes, ok, {.donor_only = false, .scale = 0.f}),
               PreconditionError);
}

}  // namespace
}  // namespace scanmend
