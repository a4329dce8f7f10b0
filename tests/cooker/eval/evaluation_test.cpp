// SPDX-License-Identifier: Apache-2.0
#include "slf/cook/eval/evaluation.h"
#include "slf/cook/encode/codec_registry.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "slf/cook/encode/encode_object.h"
#include "cooker/test_data.h"
#include "staged_files.h"

namespace slf::cook {
namespace {

using testing::lobe_plane;

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("slf_evaluation_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

SweepConfig small_config() {
  SweepConfig c;
  c.coefficients = {2, 8};
  c.clusters = 2;
  c.exemplars = 4;
  c.atoms = 12;
  c.ksvd_iterations = 3;
  return c;
}

TEST(Evaluation, SweepParamsMapCoefficientsToEachMethodsKnob) {
  const SweepConfig c = small_config();
  EXPECT_EQ(sweep_params(Method::ceob, 8, c, 1.0).t, 8u);
  EXPECT_EQ(sweep_params(Method::ceob, 8, c, 1.0).k, 4u);
  EXPECT_EQ(sweep_params(Method::cpca, 8, c, 1.0).k, 8u);
  EXPECT_EQ(sweep_params(Method::ksvd, 8, c, 1.0).k, 12u);
  EXPECT_EQ(sweep_params(Method::ksvd, 8, c, 1.0).t, 8u);
  EXPECT_EQ(sweep_params(Method::sh, 8, c, 1.0).t, 8u);
  // More coefficients than atoms: the codec's own check refuses it, naming t and k.
  EXPECT_THROW(codec_for(Method::ksvd).check(sweep_params(Method::ksvd, 13, c, 1.0), 8, 8), std::invalid_argument);
}

TEST(Evaluation, SweepGivesOneRowPerMethodAndCountAndMoreCoefficientsHelp) {
  const HrdfPlane p = lobe_plane(60, 8, 8, 3);
  const auto rows = run_sweep(p, 4.0, "lobes", -1.0, small_config());
  ASSERT_EQ(rows.size(), 8u);
  for (std::size_t j = 0; j < rows.size(); j += 2) {
    EXPECT_EQ(rows[j].method, rows[j + 1].method);
    EXPECT_EQ(rows[j].coefficients, 2u);
    EXPECT_GT(rows[j + 1].metrics.psnr_eq5, rows[j].metrics.psnr_eq5) << method_name(rows[j].method);
    EXPECT_GT(rows[j + 1].bytes, rows[j].bytes) << method_name(rows[j].method);
  }
}

TEST(Evaluation, ProgressCanCancel) {
  const HrdfPlane p = lobe_plane(30, 8, 8, 4);
  std::size_t calls = 0;
  EXPECT_THROW(run_sweep(p, 4.0, "lobes", -1.0, small_config(),
                         [&](const ProgressInfo& p) {
                           ++calls;
                           EXPECT_EQ(p.stage, "sweep");
                           EXPECT_EQ(p.total, 8u);
                           return p.done < 3;
                         }),
               Cancelled);
  EXPECT_EQ(calls, 3u);
}

TEST(Evaluation, CsvHasTheDocumentedColumnsAndReplacesAtomically) {
  SweepRow row;
  row.roughness = 0.05;
  row.method = Method::cpca;
  row.coefficients = 16;
  row.metrics.psnr_eq5 = 41.25;
  row.metrics.psnr = 50.5;
  row.bytes = 1234;
  SweepRow blank = row;
  blank.roughness = -1.0;
  const auto path = scratch("rows.csv");
  write_sweep_csv(path, {row, blank});
  EXPECT_EQ(read(path), "roughness,method,coefficients,psnr_eq5,psnr,bytes\n0.05,cpca,16,41.2500,50.5000,1234\n"
                        ",cpca,16,41.2500,50.5000,1234\n");
  EXPECT_FALSE(slf::testing::holds_staged_temporaries(path.parent_path()));
  // Writing into a missing directory fails with the path, and leaves nothing behind.
  const auto bad = scratch("missing") / "dir" / "rows.csv";
  try {
    write_sweep_csv(bad, {row});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("rows.csv"), std::string::npos);
  }
}

TEST(Evaluation, TableListsEveryRow) {
  const HrdfPlane p = lobe_plane(30, 8, 8, 5);
  const auto rows = run_sweep(p, 4.0, "lobes", -1.0, small_config());
  const std::string table = format_sweep_table(rows);
  for (const char* m : {"ceob", "cpca", "ksvd", "sh"}) EXPECT_NE(table.find(m), std::string::npos);
  EXPECT_NE(table.find("lobes"), std::string::npos);
}

TEST(Evaluation, ObjectEncodingReportsEveryPlaneAndChromaSubsamplingSavesBytes) {
  RawSlf slf = make_raw_slf(40, 8, 8);
  slf.planes[0] = lobe_plane(40, 8, 8, 6);
  slf.planes[1] = lobe_plane(40, 8, 8, 7, 2, 5.0);
  slf.planes[2] = lobe_plane(40, 8, 8, 8, 2, 5.0);
  for (auto* pl : {&slf.planes[1], &slf.planes[2]})
    for (float& v : pl->values) v *= 0.1f;
  slf.peak = 4.0f;
  ObjectEncodeParams params;
  params.method = Method::cpca;
  params.clusters = 2;
  for (auto& pp : params.planes) pp.codec.k = 4;
  const EncodedObject full = encode_object(slf, params);
  params.planes[1].subsample_2x = params.planes[2].subsample_2x = true;
  const EncodedObject sub = encode_object(slf, params);
  EXPECT_EQ(sub.planes[1].subsample, 2);
  EXPECT_EQ(sub.planes[1].m1, 4);
  EXPECT_LT(sub.bytes[1], full.bytes[1]);
  EXPECT_EQ(sub.bytes[0], full.bytes[0]);
  for (int p = 0; p < 3; ++p) EXPECT_GT(full.metrics[p].psnr_eq5, 0.0);
  EXPECT_GT(full.rgb.psnr_eq5, 0.0);
  const std::string report = format_object_report("obj", Method::cpca, sub, raw_bytes_fp16(slf));
  EXPECT_NE(report.find("Cb"), std::string::npos);
  EXPECT_NE(report.find("2x"), std::string::npos);
  // Bad per-plane parameters name the plane.
  params.planes[2].codec.k = 0;
  try {
    encode_object(slf, params);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Cr plane"), std::string::npos) << e.what();
  }
}

} // namespace
} // namespace slf::cook
