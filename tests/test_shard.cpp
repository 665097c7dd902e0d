// Sweeps over several machines: `bench --shard K/N` partitions the sweep's
// points (every point in exactly one shard, the same on every run, the modes
// of one level together), and
// `bench merge` joins the shards' folders back into the unsharded sweep,
// refusing overlaps and mismatched configs and marking each machine on the
// charts. Errors are compared, never times.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_shell.h"
#include "scratch.h"
#include "shadelab/lab/bench.h"
#include "shadelab/error.h"

namespace fs = std::filesystem;
using namespace shadelab;
using shadelab::testing::read_file;
using shadelab::testing::run_shell;
using shadelab::testing::ShellRun;

namespace {

// 9 points in 3 units (levels): sphere at two levels and torus at one, three modes.
BenchConfig tiny_config() {
  BenchConfig c;
  c.preset = "test";
  c.shapes = {bench_shape("sphere", {8, 16}), bench_shape("torus", {8})};
  c.sizes = {{48, 36}};
  c.rigs = {"reference"};
  c.warmup = 0, c.frames = 1, c.threads = 1;
  return c;
}

// Everything a row says about the image (not the time it took).
void expect_same_point(const BenchRow& a, const BenchRow& b) {
  EXPECT_EQ(a.point, b.point);
  EXPECT_EQ(a.shape, b.shape);
  EXPECT_EQ(a.level, b.level);
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.covered_pixels, b.covered_pixels);
  EXPECT_EQ(a.rmse, b.rmse) << "point " << a.point;
  EXPECT_EQ(a.max_abs, b.max_abs);
  EXPECT_EQ(a.highlight_pixels, b.highlight_pixels);
}

void write_json(const fs::path& p, const nlohmann::json& j) {
  std::ofstream(p) << j.dump(1);
}

using ShardCli = shadelab::testing::ScratchDirTest;
using ShardMerge = shadelab::testing::ScratchDirTest;

}  // namespace

TEST(BenchShard, ParsesKOverNAndRejectsEverythingElse) {
  const BenchShard a = parse_bench_shard("2/3");
  EXPECT_EQ(a.index, 2);
  EXPECT_EQ(a.count, 3);
  EXPECT_TRUE(parse_bench_shard("1/1").whole());
  EXPECT_TRUE(a.contains_unit(1) && a.contains_unit(4) && !a.contains_unit(0) && !a.contains_unit(2));
  for (const char* bad : {"3/2", "0/2", "1/0", "a/b", "1/", "/2", "1/2/3", " 1/2", "-1/2", "1", "", "1.5/2", "99999999/99999999"})
    EXPECT_THROW(parse_bench_shard(bad), UsageError) << "'" << bad << "'";
}

TEST(BenchShard, PointOrderIsTheSweepsAndCountsAgree) {
  const BenchConfig c = tiny_config();
  const std::vector<BenchPoint> points = bench_points(c);
  ASSERT_EQ(points.size(), bench_point_count(c));
  ASSERT_EQ(points.size(), 9u);
  // The unsharded sweep measures them in exactly this order.
  const std::vector<BenchRow> rows = run_bench(c);
  ASSERT_EQ(rows.size(), points.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(points[i].index, i);
    EXPECT_EQ(rows[i].point, i);
    EXPECT_EQ(rows[i].shape, points[i].shape);
    EXPECT_EQ(rows[i].level, points[i].level);
    EXPECT_EQ(rows[i].mode, points[i].mode);
    EXPECT_FALSE(rows[i].host.empty());
    EXPECT_FALSE(rows[i].cpu.empty());
  }
}

TEST(BenchShard, ShardsPartitionTheSweepDeterministically) {
  BenchConfig whole = tiny_config();
  const std::vector<BenchRow> all = run_bench(whole);
  for (int n : {1, 2, 3}) {
    std::multiset<std::size_t> seen;
    std::size_t counted = 0;
    for (int k = 1; k <= n; ++k) {
      BenchConfig c = tiny_config();
      c.shard = BenchShard{k, n};
      const std::vector<BenchRow> rows = run_bench(c);
      EXPECT_EQ(rows.size(), bench_shard_point_count(c)) << k << "/" << n;
      counted += bench_shard_point_count(c);
      for (const BenchRow& r : rows) {
        EXPECT_EQ((r.point / 3) % std::size_t(n), std::size_t(k - 1)) << k << "/" << n << ": a level's modes stay together";
        seen.insert(r.point);
        expect_same_point(r, all[r.point]);
      }
    }
    EXPECT_EQ(counted, all.size()) << n;
    ASSERT_EQ(seen.size(), all.size()) << "N = " << n << ": every point exactly once";
    for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(seen.count(i), 1u) << "point " << i << ", N = " << n;
  }
  // The same shard twice: the same points.
  BenchConfig c = tiny_config();
  c.shard = BenchShard{2, 3};
  const auto a = run_bench(c), b = run_bench(c);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) expect_same_point(a[i], b[i]);
  // More shards than levels: an empty shard is a usage error, not an empty file.
  c.shard = BenchShard{4, 4};
  EXPECT_THROW(run_bench(c), UsageError);
}

TEST_F(ShardMerge, MergedShardsAreTheUnshardedSweep) {
  const BenchConfig whole = tiny_config();
  const std::vector<BenchRow> all = run_bench(whole);
  const MachineInfo machine = machine_info();
  std::vector<BenchRun> runs;
  for (int k = 1; k <= 3; ++k) {
    BenchConfig c = tiny_config();
    c.shard = BenchShard{k, 3};
    const std::string d = p("s" + std::to_string(k));
    write_bench_outputs(d, c, run_bench(c), machine, 0.01, "test");
    runs.push_back(read_bench_run(d));
    EXPECT_EQ(runs.back().shard.index, k);
    EXPECT_EQ(runs.back().machine.host, machine.host);
  }
  const BenchMerged m = merge_bench_runs(runs);
  EXPECT_TRUE(m.info.missing.empty());
  EXPECT_TRUE(m.config.shard.whole());
  ASSERT_EQ(m.rows.size(), all.size());
  for (std::size_t i = 0; i < all.size(); ++i) expect_same_point(m.rows[i], all[i]);

  // A shard left out: its points are listed as missing.
  const BenchMerged partial = merge_bench_runs({runs[0], runs[2]});
  EXPECT_EQ(partial.rows.size(), 6u);
  EXPECT_EQ(partial.info.missing, (std::vector<std::size_t>{3, 4, 5}));
  // A shard twice, or shards of two different splits that overlap.
  EXPECT_THROW(merge_bench_runs({runs[0], runs[1], runs[1]}), InputError);
  BenchConfig half = tiny_config();
  half.shard = BenchShard{1, 2};
  write_bench_outputs(p("h1"), half, run_bench(half), machine, 0.01, "test");
  EXPECT_THROW(merge_bench_runs({runs[0], read_bench_run(p("h1"))}), InputError) << "point 0 is in 1/3 and 1/2";
  // Another sweep's shard.
  BenchConfig other = tiny_config();
  other.frames = 2;
  other.shard = BenchShard{2, 3};
  write_bench_outputs(p("o2"), other, run_bench(other), machine, 0.01, "test");
  try {
    merge_bench_runs({runs[0], read_bench_run(p("o2")), runs[2]});
    ADD_FAILURE() << "mismatched configs merged";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("timed frames"), std::string::npos) << e.what();
  }
  // A folder that is not a bench output.
  EXPECT_THROW(read_bench_run(p("nowhere")), InputError);
}

TEST_F(ShardCli, ShardsThenMergeMarkEachMachine) {
  const std::string grid = "bench --quick --sizes 48x36 --levels 8,16 --warmup 0 --threads 1 -q";
  for (int k = 1; k <= 3; ++k) {
    const ShellRun r = run_shell(grid + " --frames 1 --shard " + std::to_string(k) + "/3 --out " + p("s" + std::to_string(k)));
    ASSERT_EQ(r.code, 0) << r.out;
  }
  // The CSV records who timed each row.
  const std::string csv = read_file(dir / "s1" / "results.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_NE(header.find(",point,host,cpu"), std::string::npos) << header;
  // Pretend shard 2 ran elsewhere.
  nlohmann::json j = nlohmann::json::parse(read_file(dir / "s2" / "results.json"));
  const std::string here = j["rows"][0]["host"];
  ASSERT_FALSE(here.empty());
  for (auto& row : j["rows"]) row["host"] = "other-box", row["cpu"] = "Other CPU 9000";
  j["machine"]["host"] = "other-box";
  write_json(dir / "s2" / "results.json", j);

  const ShellRun m = run_shell("bench merge " + p("s1") + " " + p("s2") + " " + p("s3") + " --out " + p("m"));
  ASSERT_EQ(m.code, 0) << m.out;
  EXPECT_NE(m.out.find("12 of 12 points, timed on 2 machines"), std::string::npos) << m.out;
  const auto merged = nlohmann::json::parse(read_file(dir / "m" / "results.json"));
  ASSERT_EQ(merged["rows"].size(), 12u);
  for (std::size_t i = 0; i < 12; ++i) {
    EXPECT_EQ(merged["rows"][i]["point"], i);
    EXPECT_EQ(merged["rows"][i]["host"], (i / 3) % 3 == 1 ? "other-box" : here);
  }
  EXPECT_EQ(merged["shard"]["count"], 1);
  EXPECT_EQ(merged["merge"]["sources"].size(), 3u);
  EXPECT_TRUE(merged["merge"]["missing_points"].empty());
  for (const char* f : {"results.csv", "error_vs_time.svg", "error_vs_time.png", "error_vs_triangles.svg", "time_vs_triangles.svg"})
    EXPECT_TRUE(fs::exists(dir / "m" / f)) << f;
  const std::string svg = read_file(dir / "m" / "time_vs_triangles.svg");
  EXPECT_NE(svg.find("timed on other-box (Other CPU 9000)"), std::string::npos) << "a legend entry per machine";
  EXPECT_NE(svg.find("timed on " + here + " ("), std::string::npos);
  // An unsharded chart has no machine entries.
  EXPECT_EQ(read_file(dir / "s1" / "time_vs_triangles.svg").find("timed on "), std::string::npos);

  // Missing shard: exit 1 and nothing written, unless --allow-missing.
  const ShellRun missing = run_shell("bench merge " + p("s1") + " " + p("s3") + " --out " + p("part"));
  EXPECT_EQ(missing.code, 1) << missing.out;
  EXPECT_NE(missing.out.find("3 of the sweep's 12 points are in none"), std::string::npos) << missing.out;
  EXPECT_NE(missing.out.find("point 4: sphere L16 gouraud 48x36 reference"), std::string::npos) << missing.out;
  EXPECT_FALSE(fs::exists(p("part")));
  ASSERT_EQ(run_shell("bench merge " + p("s1") + " " + p("s3") + " --allow-missing --out " + p("part")).code, 0);
  EXPECT_EQ(nlohmann::json::parse(read_file(dir / "part" / "results.json"))["merge"]["missing_points"].size(), 3u);

  // Overlap, another sweep, not a bench folder: exit 3 naming the problem.
  const ShellRun dup = run_shell("bench merge " + p("s1") + " " + p("s1") + " --out " + p("d"));
  EXPECT_EQ(dup.code, 3) << dup.out;
  EXPECT_NE(dup.out.find("overlap"), std::string::npos) << dup.out;
  ASSERT_EQ(run_shell(grid + " --frames 2 --shard 2/3 --out " + p("f2")).code, 0);
  const ShellRun cfg = run_shell("bench merge " + p("s1") + " " + p("f2") + " " + p("s3") + " --out " + p("d"));
  EXPECT_EQ(cfg.code, 3) << cfg.out;
  EXPECT_NE(cfg.out.find("not the same sweep"), std::string::npos) << cfg.out;
  EXPECT_EQ(run_shell("bench merge " + p("nowhere") + " --out " + p("d")).code, 3);
  EXPECT_EQ(run_shell("bench merge --out " + p("d")).code, 2) << "no folders";
  EXPECT_FALSE(fs::exists(p("d")));
}

TEST_F(ShardCli, BadShardsAreUsageErrors) {
  for (const char* bad : {"3/2", "0/2", "1/0", "a/b", "2", "1/2/3"}) {
    const ShellRun r = run_shell(std::string("bench --quick --shard ") + bad + " --out " + p("o"));
    EXPECT_EQ(r.code, 2) << bad << ": " << r.out;
    EXPECT_NE(r.out.find("--shard '" + std::string(bad) + "'"), std::string::npos) << r.out;
  }
  EXPECT_FALSE(fs::exists(p("o")));
}
