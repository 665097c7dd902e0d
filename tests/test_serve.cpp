// `shadelab serve` over HTTP: a server on an ephemeral loopback port (in
// this process for the API, the real binary for signals), every endpoint and
// error status, traversal attempts, a flood of concurrent requests, and the
// API's PNG against `shadelab render` of the same scene.
#include <gtest/gtest.h>
#include <httplib.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli_shell.h"
#include "scratch.h"
#include "serve/api.h"
#include "serve/http_server.h"
#include "serve/json_members.h"
#include "serve/model_dir.h"
#include "serve/page_assets.h"
#include "serve/png_fast.h"
#include "serve/render_queue.h"
#include "serve/render_request.h"
#include "shadelab/illumination.h"
#include "shadelab/image_io.h"

namespace fs = std::filesystem;
using nlohmann::json;
using shadelab::testing::run_shell;

namespace {

constexpr const char* kCubeObj =
    "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n";
constexpr const char* kSecretObj = "# outside --models\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

// A small scene every render test uses (64x48 keeps 200 renders quick).
std::string scene_body(const std::string& mode, const std::string& extra = "", int shininess = 40) {
  return R"({"image": {"width": 64, "height": 48}, "shading": {"mode": ")" + mode +
         R"("}, "material": {"kd": [0.8, 0.3, 0.2], "ks": 0.6, "shininess": )" + std::to_string(shininess) + R"(},
  "lights": [{"type": "point", "position": [3, 4, 5], "color": 1}])" + extra + "}";
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

shadelab::Image decode_png(const std::string& bytes, const fs::path& scratch) {
  write(scratch, bytes);
  return shadelab::read_image(scratch.string());
}

// A server in this process on 127.0.0.1:<any free port>.
struct TestServer {
  shadelab::serve::RenderQueue queue;
  shadelab::serve::Api api;
  shadelab::serve::HttpServer http;
  int port = -1;
  std::thread thread;
  TestServer(const std::string& models, shadelab::serve::ServeLimits limits, std::size_t queue_capacity = 16)
      : queue(1, queue_capacity),
        api(models.empty() ? shadelab::serve::ModelDir() : shadelab::serve::ModelDir(models), limits, 2, queue),
        http(api, 64) {
    port = http.bind("127.0.0.1", 0);
    thread = std::thread([this] { http.run(); });
  }
  ~TestServer() {
    http.stop();
    thread.join();
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port);
    c.set_read_timeout(120, 0);
    c.set_connection_timeout(10, 0);
    return c;
  }
};

class Serve : public shadelab::testing::ScratchDirTest {
 protected:
  fs::path models;
  void SetUp() override {
    ScratchDirTest::SetUp();
    models = dir / "models";
    write(models / "cube.obj", kCubeObj);
    write(models / "sub" / "cube2.obj", kCubeObj);
    write(dir / "outside" / "secret.obj", kSecretObj);
    fs::create_symlink(dir / "outside" / "secret.obj", models / "escape.obj");   // a file symlink out of DIR
    fs::create_directory_symlink(dir / "outside", models / "linkdir");         // a folder symlink out of DIR
    fs::create_symlink(models / "cube.obj", models / "alias.obj");              // a symlink that stays inside
  }
  static shadelab::serve::ServeLimits small_limits() {
    shadelab::serve::ServeLimits l;
    l.scene.max_image_side = 512;
    l.scene.max_triangles = 100000;
    l.max_body_bytes = 16 * 1024;
    l.max_query_bytes = 256;
    l.max_level = 512;
    return l;
  }
  static std::string error_of(const httplib::Result& r) {
    if (!r) return "(no response)";
    const json j = json::parse(r->body, nullptr, false);
    EXPECT_TRUE(j.is_object() && j.contains("error") && j["error"].is_string()) << "not a JSON error: " << r->body;
    return j.is_object() && j.contains("error") ? j["error"].get<std::string>() : "";
  }
};

}  // namespace

TEST(ServeJsonMembers, BlanksOnlyTheNamedMembersAndKeepsLines) {
  const std::string text = "{\n \"a\": 1,\n \"shape\": \"s\",\n \"b\": [1, {\"level\": 2}],\n \"level\": 3\n}";
  const auto s = shadelab::serve::strip_members(text, {"shape", "level"});
  ASSERT_TRUE(s);
  EXPECT_EQ(s->found, (std::vector<std::string>{"shape", "level"}));
  EXPECT_EQ(std::count(s->text.begin(), s->text.end(), '\n'), std::count(text.begin(), text.end(), '\n'));
  const json j = json::parse(s->text);
  EXPECT_EQ(j, json::parse(R"({"a": 1, "b": [1, {"level": 2}]})"));  // nested "level" stays
  EXPECT_FALSE(shadelab::serve::strip_members("{\"a\": }", {"a"}));
  EXPECT_FALSE(shadelab::serve::strip_members("[1]", {"a"}));
  const auto only = shadelab::serve::strip_members(R"({"shape": 1, "level": 2})", {"shape", "level"});
  ASSERT_TRUE(only);
  EXPECT_EQ(json::parse(only->text), json::object());
}

TEST_F(Serve, ModelListHasOnlyFilesInsideTheFolder) {
  const shadelab::serve::ModelDir md(models.string());
  EXPECT_EQ(md.names(), (std::vector<std::string>{"alias.obj", "cube.obj", "sub/cube2.obj"}));
  for (const std::string& name : std::vector<std::string>{"escape.obj", "linkdir/secret.obj", "../outside/secret.obj", "sub/../cube.obj",
                                 (models / "cube.obj").string(), "/etc/passwd", "", "."})
    EXPECT_FALSE(md.path_of(name)) << name;
}

TEST_F(Serve, GetModelsListsModelsIlluminationModelsAndTheirParameters) {
  TestServer s(models.string(), small_limits());
  const auto r = s.client().Get("/api/models");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  const json j = json::parse(r->body);
  EXPECT_EQ(j["models"], json({"alias.obj", "cube.obj", "sub/cube2.obj"}));
  const auto registry = shadelab::illumination_models();
  ASSERT_EQ(j["illumination"].size(), registry.size());
  for (std::size_t i = 0; i < registry.size(); ++i) {
    EXPECT_EQ(j["illumination"][i]["name"], registry[i].name);
    ASSERT_EQ(j["illumination"][i]["params"].size(), registry[i].params.size());
    for (std::size_t k = 0; k < registry[i].params.size(); ++k) {
      EXPECT_EQ(j["illumination"][i]["params"][k]["name"], registry[i].params[k].name);
      EXPECT_EQ(j["illumination"][i]["params"][k]["default"], registry[i].params[k].default_value);
    }
  }
  EXPECT_EQ(j["limits"]["max_image_side"], 512);
}

TEST_F(Serve, ServesEveryCompiledInPageAssetAndNothingElse) {
  TestServer s("", small_limits());
  auto c = s.client();
  ASSERT_FALSE(shadelab::serve::page_assets().empty());
  for (const auto& a : shadelab::serve::page_assets()) {
    const auto r = c.Get(std::string(a.path));
    ASSERT_TRUE(r) << a.path;
    EXPECT_EQ(r->status, 200) << a.path;
    EXPECT_EQ(r->body, std::string(a.bytes)) << a.path;
    EXPECT_EQ(r->get_header_value("Content-Type"), std::string(a.content_type));
  }
  const auto root = c.Get("/");
  ASSERT_TRUE(root);
  EXPECT_NE(root->body.find("/app.js"), std::string::npos);
  // Traversal in the URL reaches no file: there is no file route at all.
  for (const std::string path : {"/../../etc/passwd", "/..%2f..%2fetc%2fpasswd", "/%2e%2e/%2e%2e/etc/passwd",
                                 "/api/../../etc/passwd", "/models/cube.obj", "/cube.obj"}) {
    const auto r = c.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_TRUE(r->status == 404 || r->status == 400) << path << " -> " << r->status;
    EXPECT_EQ(r->body.find("root:"), std::string::npos);
    error_of(r);
  }
}

TEST_F(Serve, EveryErrorStatusIsJsonAndNamesTheProblem) {
  TestServer s(models.string(), small_limits());
  auto c = s.client();
  auto post = [&](const std::string& body) { return c.Post("/api/render", body, "application/json"); };
  struct Case {
    std::string body;
    int status;
    std::string says;
  };
  const std::vector<Case> cases = {
      {R"({"lihgts": []})", 400, "did you mean 'lights'"},
      {"{\n\"image\": {\"width\": 64,}\n}", 400, "request:2"},
      {R"({"shading": {"mode": "phong"}, "shading": {"mode": "flat"}})", 400, "shading"},
      {R"({"material": {"shininess": -1}})", 400, "shininess"},
      {R"({"shape": "cube:0,0,0,1"})", 400, "shape"},
      {R"({"shape": "sphere:0,0,0,1", "level": 2})", 400, "level"},
      {R"({"shape": "sphere:0,0,0,1", "level": 1.5})", 400, "level"},
      {R"({"level": 8})", 400, "level"},
      {R"({"shape": "sphere:0,0,0,1", "output": "exacct"})", 400, "did you mean 'exact'"},
      {R"({"output": "heatmap"})", 400, "shape"},
      {R"({"shape": "sphere:0,0,0,1", "heatmap_scale": 0})", 400, "heatmap_scale"},
      {R"({"shape": "sphere:0,0,0,1", "shape": "sphere:0,0,0,2"})", 400, "twice"},
      {R"({"shape": "sphere:0,0,0,1", "model": "cube.obj"})", 400, "not both"},
      {R"({"model": "cub.obj"})", 400, "did you mean 'cube.obj'"},
      {R"({"shading": {"lighting": "blin-phong"}})", 400, "blinn-phong"},
      {R"({"camera": {"eye": [0, 0, 0], "target": [0, 0, 0]}})", 400, "eye"},
      {R"({"image": {"width": 4000, "height": 10}})", 413, "limit"},
      {R"({"shape": "sphere:0,0,0,1", "level": 512, "image": {"width": 64, "height": 48}})", 413, "triangles"},
      {"[1, 2]", 400, "object"},
      {R"({"shape": tru})", 400, "not valid JSON"},
      {R"({"image": {"width": 16, "height": 16}, "lights": [{"type": "area", "center": [0, 3, 0], "u": [1, 0, 0],
          "v": [0, 0, 1], "samples": [64, 64]}]})", 413, "lights"},
  };
  for (const Case& k : cases) {
    const auto r = post(k.body);
    ASSERT_TRUE(r) << k.body;
    EXPECT_EQ(r->status, k.status) << k.body << " -> " << r->body;
    EXPECT_NE(error_of(r).find(k.says), std::string::npos) << k.body << " -> " << r->body;
  }
  const auto big = post(std::string(20 * 1024, ' ') + "{}");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 413);
  error_of(big);
  const auto query = c.Get("/api/models?" + std::string(300, 'q'));
  ASSERT_TRUE(query);
  EXPECT_EQ(query->status, 414);
  error_of(query);
  const auto wrong_method = c.Get("/api/render");
  ASSERT_TRUE(wrong_method);
  EXPECT_EQ(wrong_method->status, 405);
  error_of(wrong_method);
  const auto wrong_method2 = c.Post("/api/models", "{}", "application/json");
  ASSERT_TRUE(wrong_method2);
  EXPECT_EQ(wrong_method2->status, 405);
  const auto missing = c.Get("/api/nothing");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  error_of(missing);
  // DNS rebinding: a foreign Host name is refused on a loopback server.
  const auto foreign = c.Get("/api/models", {{"Host", "attacker.example:80"}});
  ASSERT_TRUE(foreign);
  EXPECT_EQ(foreign->status, 403);
  error_of(foreign);
}

TEST_F(Serve, TraversalAndSymlinksOutOfTheModelFolderAreRefused) {
  TestServer s(models.string(), small_limits());
  auto c = s.client();
  const std::string outside = (dir / "outside" / "secret.obj").string();
  for (const std::string& name : std::vector<std::string>{"../outside/secret.obj", "escape.obj", "linkdir/secret.obj", outside,
                                 "sub/../cube.obj", "./cube.obj", "/etc/passwd", "..", "cube.obj/"}) {
    const auto r = c.Post("/api/render", json{{"model", name}, {"image", {{"width", 16}, {"height", 16}}}}.dump(),
                          "application/json");
    ASSERT_TRUE(r) << name;
    EXPECT_EQ(r->status, 400) << name << " -> " << r->body;
    EXPECT_NE(error_of(r).find("model"), std::string::npos) << r->body;
  }
  for (const std::string name : {"cube.obj", "sub/cube2.obj", "alias.obj"}) {
    const auto r = c.Post("/api/render", json{{"model", name}, {"image", {{"width", 16}, {"height", 16}}}}.dump(),
                          "application/json");
    ASSERT_TRUE(r) << name;
    EXPECT_EQ(r->status, 200) << name << " -> " << r->body;
    EXPECT_EQ(r->get_header_value("X-Shadelab-Triangles"), "12");
  }
}

TEST_F(Serve, FullQueueAndSpentTimeBudgetAnswer503AtOnce) {
  {
    TestServer s("", small_limits(), 0);  // nothing may wait
    const auto held = s.queue.acquire(std::chrono::steady_clock::now());
    ASSERT_TRUE(held);
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = s.client().Post("/api/render", scene_body("phong"), "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 503);
    EXPECT_NE(error_of(r).find("busy"), std::string::npos);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));  // not a hang, not a wait for the slot
  }
  {
    shadelab::serve::ServeLimits l = small_limits();
    l.time_budget = std::chrono::milliseconds(200);
    TestServer s("", l, 4);
    const auto held = s.queue.acquire(std::chrono::steady_clock::now());
    ASSERT_TRUE(held);
    const auto r = s.client().Post("/api/render", scene_body("phong"), "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 503);
    EXPECT_NE(error_of(r).find("busy"), std::string::npos);
  }
}

TEST_F(Serve, HeadersCarryThePanelNumbers) {
  TestServer s("", small_limits());
  auto c = s.client();
  const auto mesh = c.Post("/api/render", scene_body("gouraud", R"(, "shape": "sphere:0,0,0,1", "level": 12)"), "application/json");
  ASSERT_TRUE(mesh);
  ASSERT_EQ(mesh->status, 200) << mesh->body;
  EXPECT_EQ(mesh->get_header_value("Content-Type"), "image/png");
  EXPECT_EQ(mesh->get_header_value("X-Shadelab-Triangles"), "120");  // 12 segments x 6 rings, poles as triangles
  EXPECT_EQ(mesh->get_header_value("X-Shadelab-Mode"), "gouraud");
  EXPECT_EQ(mesh->get_header_value("X-Shadelab-Size"), "64x48");
  EXPECT_GT(std::stod(mesh->get_header_value("X-Shadelab-Rmse")), 0.0);
  EXPECT_GE(std::stod(mesh->get_header_value("X-Shadelab-Max-Error")), std::stod(mesh->get_header_value("X-Shadelab-Rmse")));
  EXPECT_GE(std::stod(mesh->get_header_value("X-Shadelab-Ms")), 0.0);
  const auto heat = c.Post("/api/render", scene_body("gouraud", R"(, "shape": "sphere:0,0,0,1", "level": 12, "output": "heatmap")"),
                           "application/json");
  ASSERT_TRUE(heat);
  ASSERT_EQ(heat->status, 200) << heat->body;
  EXPECT_EQ(heat->get_header_value("X-Shadelab-Rmse"), mesh->get_header_value("X-Shadelab-Rmse"));
  EXPECT_EQ(heat->get_header_value("X-Shadelab-Heatmap-Scale"), mesh->get_header_value("X-Shadelab-Max-Error"));
  const shadelab::Image h = decode_png(heat->body, dir / "heat.png");
  EXPECT_GT(h.width, 64);  // the panel plus its colour bar
  EXPECT_EQ(h.height, 64);  // at least 64 tall (render_heatmap)
}

TEST_F(Serve, PngEqualsShadelabRenderOfTheSameScene) {
  TestServer s(models.string(), small_limits());
  auto c = s.client();
  struct View {
    std::string body, cli_flags;
  };
  const std::vector<View> views = {
      {scene_body("gouraud"), ""},
      {scene_body("flat", R"(, "model": "cube.obj", "camera": {"eye": [2, 3, 4]})"), ""},
      {scene_body("mask", R"(, "model": "sub/cube2.obj")"), ""},
      {R"({"image": {"width": 64, "height": 48}, "shading": {"mode": "phong", "terms": ["ambient", "diffuse"]},
          "ambient": [0.5, 0.4, 0.3], "lights": [{"type": "directional", "direction": [1, 1, 1], "color": [1, 0.5, 0.2]}]})",
       ""},
      {scene_body("phong", R"(, "shape": "torus:0,0,0,1,0.35", "output": "exact")"), "--shape torus:0,0,0,1,0.35"},
  };
  int k = 0;
  for (const View& v : views) {
    // The body minus the server's own keys is a scene file; the model
    // names resolve against the scene file's folder, so it goes into DIR.
    json scene = json::parse(v.body);
    for (const std::string& key : shadelab::serve::extra_keys()) scene.erase(key);
    const fs::path file = models / ("view" + std::to_string(k) + ".json");
    write(file, scene.dump(1));
    const auto r = c.Post("/api/render", v.body, "application/json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << v.body << " -> " << r->body;
    const std::string cli_png = p("cli" + std::to_string(k) + ".png");
    const auto run = run_shell("render --scene " + file.string() + " " + v.cli_flags + " -o " + cli_png);
    ASSERT_EQ(run.code, 0) << run.out;
    const shadelab::Image api = decode_png(r->body, dir / ("api" + std::to_string(k) + ".png"));
    const shadelab::Image cli = shadelab::read_image(cli_png);
    ASSERT_EQ(api.width, cli.width);
    ASSERT_EQ(api.height, cli.height);
    int differing = 0;
    for (std::size_t i = 0; i < api.rgb.size(); ++i) differing += api.rgb[i] != cli.rgb[i];
    EXPECT_EQ(differing, 0) << v.body;
    ++k;
  }
}

namespace {

// A multipart/form-data answer of POST /api/panels: part name -> bytes.
std::map<std::string, std::string> form_parts(const httplib::Result& r) {
  std::map<std::string, std::string> parts;
  const std::string type = r->get_header_value("Content-Type");
  const std::string prefix = "multipart/form-data; boundary=";
  EXPECT_EQ(type.rfind(prefix, 0), 0u) << type;
  if (type.rfind(prefix, 0) != 0) return parts;
  const std::string delimiter = "--" + type.substr(prefix.size());
  const std::string& b = r->body;
  std::size_t at = b.find(delimiter);
  while (at != std::string::npos && b.compare(at + delimiter.size(), 2, "--") != 0) {
    const std::size_t head = at + delimiter.size() + 2, body = b.find("\r\n\r\n", head);
    if (body == std::string::npos) break;
    const std::string headers = b.substr(head, body - head);
    const std::size_t name = headers.find("name=\"") + 6;
    const std::size_t next = b.find("\r\n" + delimiter, body + 4);
    if (next == std::string::npos) break;
    parts[headers.substr(name, headers.find('"', name) - name)] = b.substr(body + 4, next - body - 4);
    at = next + 2;
  }
  return parts;
}

// The /api/render body of one panel of a /api/panels body.
std::string panel_body(json scene, const json& panel) {
  scene.erase("panels");
  if (panel.contains("mode")) scene["shading"]["mode"] = panel["mode"];
  if (panel.contains("output")) scene["output"] = panel["output"];
  return scene.dump();
}

}  // namespace

// Every panel of a batch is the /api/render of its own body: the same pixels
// (the batch's PNGs come from encode_png_fast, so the bytes differ) and the
// same numbers in its headers.
TEST_F(Serve, PanelsAreTheRendersOfEachPanelsBody) {
  const std::vector<json> batches = {
      json::parse(scene_body("flat", R"(, "shape": "sphere:0,0,0,1", "level": 10, "panels": [{"mode": "flat"},
          {"mode": "gouraud"}, {"mode": "phong"}, {"mode": "phong", "output": "exact"}, {"mode": "flat", "output": "heatmap"},
          {"mode": "gouraud", "output": "heatmap"}, {"mode": "phong", "output": "heatmap"}])")),
      json::parse(scene_body("phong", R"(, "model": "cube.obj", "panels": [{"mode": "flat"}, {"mode": "gouraud"}, {}])")),
      json::parse(scene_body("mask", R"(, "shape": "torus:0,0,0,1,0.35", "heatmap_scale": 0.5, "panels": [{},
          {"output": "exact"}, {"output": "heatmap"}])")),
  };
  for (const std::size_t cache : {std::size_t{0}, std::size_t{64} << 20}) {
    shadelab::serve::ServeLimits l = small_limits();
    l.cache_bytes = cache;
    TestServer s(models.string(), l);
    auto c = s.client();
    int k = 0;
    for (const json& batch : batches) {
      const auto r = c.Post("/api/panels", batch.dump(), "application/json");
      ASSERT_TRUE(r);
      ASSERT_EQ(r->status, 200) << batch.dump() << " -> " << r->body;
      EXPECT_NE(r->get_header_value("Server-Timing").find("exact;dur="), std::string::npos);
      std::map<std::string, std::string> parts = form_parts(r);
      ASSERT_EQ(parts.size(), batch["panels"].size() + 1);
      const json meta = json::parse(parts["panels"])["panels"];
      ASSERT_EQ(meta.size(), batch["panels"].size());
      // "bytes": where each PNG lies, counted from the end of the part "panels".
      const std::string boundary = r->get_header_value("Content-Type").substr(r->get_header_value("Content-Type").find('=') + 1);
      const std::size_t meta_end = r->body.find("\r\n--" + boundary, r->body.find("\r\n\r\n"));
      for (std::size_t i = 0; i < meta.size(); ++i) {
        const std::size_t begin = meta[i]["bytes"][0], end = meta[i]["bytes"][1];
        EXPECT_TRUE(r->body.substr(meta_end + begin, end - begin) == parts["panel" + std::to_string(i)]) << "bytes of panel " << i;
      }
      for (std::size_t i = 0; i < meta.size(); ++i) {
        const std::string body = panel_body(batch, batch["panels"][i]);
        const auto one = c.Post("/api/render", body, "application/json");
        ASSERT_TRUE(one);
        ASSERT_EQ(one->status, 200) << body << " -> " << one->body;
        const std::string tag = std::to_string(cache) + "-" + std::to_string(k) + "-" + std::to_string(i);
        const shadelab::Image mine = decode_png(parts["panel" + std::to_string(i)], dir / ("batch" + tag + ".png"));
        const shadelab::Image ref = decode_png(one->body, dir / ("one" + tag + ".png"));
        ASSERT_EQ(mine.width, ref.width) << body;
        ASSERT_EQ(mine.height, ref.height) << body;
        EXPECT_TRUE(mine.rgb == ref.rgb) << "panel " << i << " is not the render of " << body;
        for (const auto& [key, value] : meta[i]["headers"].items()) {
          if (key == "X-Shadelab-Ms") continue;  // the render's time: the same frame, but timed when it was made
          EXPECT_EQ(value, one->get_header_value(key)) << key << " of " << body;
        }
        for (const char* key : {"X-Shadelab-Triangles", "X-Shadelab-Mode", "X-Shadelab-Size", "X-Shadelab-Eye"})
          EXPECT_TRUE(meta[i]["headers"].contains(key)) << key;
      }
      ++k;
    }
  }
}

TEST_F(Serve, PanelsErrorsAreJsonAndNameTheProblem) {
  TestServer s(models.string(), small_limits());
  auto c = s.client();
  const std::string shape = R"({"image": {"width": 32, "height": 24}, "shape": "sphere:0,0,0,1", )";
  struct Case {
    std::string body;
    int status;
    std::string says;
  };
  std::string seventeen = R"("panels": [{})";
  for (int i = 1; i < 17; ++i) seventeen += ", {}";
  seventeen += "]}";
  const std::vector<Case> cases = {
      {R"({"image": {"width": 32, "height": 24}})", 400, "panels is missing"},
      {shape + R"("panels": {"mode": "flat"}})", 400, "array"},
      {shape + R"("panels": []})", 400, "1 to 16"},
      {shape + seventeen, 400, "got 17 panels"},
      {shape + R"("panels": ["flat"]})", 400, "panels[0] must be an object"},
      {shape + R"("panels": [{}, {"mdoe": "flat"}]})", 400, "panels[1]"},
      {shape + R"("panels": [{"mdoe": "flat"}]})", 400, "did you mean 'mode'"},
      {shape + R"("panels": [{"mode": "flot"}]})", 400, "did you mean 'flat'"},
      {shape + R"("panels": [{"mode": 3}]})", 400, "panels[0].mode"},
      {shape + R"("panels": [{"output": "exacct"}]})", 400, "did you mean 'exact'"},
      {R"({"panels": [{"output": "heatmap"}]})", 400, "needs \"shape\""},
      {shape + R"("output": "exact", "panels": [{}]})", 400, "per panel"},
      {shape + R"("panels": [{}], "panels": [{}]})", 400, "twice"},
      {shape + R"("panels": [tru]})", 400, "not valid JSON"},
      {"{\n\"image\": {\"width\": 32,},\n\"panels\": [{}]\n}", 400, "request:2"},
      {R"({"lihgts": [], "panels": [{}]})", 400, "did you mean 'lights'"},
      {R"({"shading": {"mode": "phong"}, "shading": {"mode": "flat"}, "panels": [{}]})", 400, "shading"},
      {shape + R"("level": 2, "panels": [{}]})", 400, "level"},
      {R"({"model": "../outside/secret.obj", "panels": [{}]})", 400, "model"},
      {R"({"model": "cub.obj", "panels": [{}]})", 400, "did you mean 'cube.obj'"},
      {"[1, 2]", 400, "object"},
      {R"({"image": {"width": 4000, "height": 10}, "panels": [{}]})", 413, "limit"},
      {shape + R"("level": 512, "panels": [{}]})", 413, "triangles"},
      {R"({"image": {"width": 16, "height": 16}, "lights": [{"type": "area", "center": [0, 3, 0], "u": [1, 0, 0],
          "v": [0, 0, 1], "samples": [64, 64]}], "panels": [{}]})", 413, "lights"},
  };
  for (const Case& k : cases) {
    const auto r = c.Post("/api/panels", k.body, "application/json");
    ASSERT_TRUE(r) << k.body;
    EXPECT_EQ(r->status, k.status) << k.body << " -> " << r->body;
    EXPECT_NE(error_of(r).find(k.says), std::string::npos) << k.body << " -> " << r->body;
  }
  const auto big = c.Post("/api/panels", std::string(20 * 1024, ' ') + "{}", "application/json");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 413);
  error_of(big);
  const auto wrong_method = c.Get("/api/panels");
  ASSERT_TRUE(wrong_method);
  EXPECT_EQ(wrong_method->status, 405);
  EXPECT_NE(error_of(wrong_method).find("POST"), std::string::npos);
}

TEST_F(Serve, PanelsFullQueueAndSpentTimeBudgetAnswer503AtOnce) {
  const std::string body = scene_body("flat", R"(, "shape": "sphere:0,0,0,1", "panels": [{}, {"output": "exact"}])");
  {
    TestServer s("", small_limits(), 0);
    const auto held = s.queue.acquire(std::chrono::steady_clock::now());
    ASSERT_TRUE(held);
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = s.client().Post("/api/panels", body, "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 503);
    EXPECT_NE(error_of(r).find("busy"), std::string::npos);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  }
  {
    shadelab::serve::ServeLimits l = small_limits();
    l.time_budget = std::chrono::milliseconds(200);
    TestServer s("", l, 4);
    const auto held = s.queue.acquire(std::chrono::steady_clock::now());
    ASSERT_TRUE(held);
    const auto r = s.client().Post("/api/panels", body, "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 503);
    EXPECT_NE(error_of(r).find("busy"), std::string::npos);
  }
}

// Concurrent batches (each one queue slot) and single renders of the same
// views: every answer 200 or 503, every 200 the serial answer.
TEST_F(Serve, ConcurrentPanelsAre200Or503AndMatchSerialAnswers) {
  shadelab::serve::ServeLimits l = small_limits();
  l.time_budget = std::chrono::milliseconds(60000);
  std::vector<std::pair<std::string, std::string>> requests;  // endpoint, body
  for (int shininess : {10, 40, 80})
    requests.emplace_back("/api/panels", scene_body("flat", R"(, "shape": "sphere:0,0,0,1", "level": 10, "panels": [{"mode": "flat"},
        {"mode": "phong"}, {"output": "exact"}, {"mode": "flat", "output": "heatmap"}, {"mode": "phong", "output": "heatmap"}])", shininess));
  requests.emplace_back("/api/render", scene_body("phong", R"(, "shape": "sphere:0,0,0,1", "level": 10, "output": "heatmap")", 40));
  // An answer's images: the PNG, or each panel's (the part "panels" also
  // carries each render's time, which differs between servers).
  auto images = [](const std::string& path, const httplib::Result& r) {
    std::map<std::string, std::string> out = path == "/api/panels" ? form_parts(r) : std::map<std::string, std::string>{{"png", r->body}};
    out.erase("panels");
    return out;
  };
  std::vector<std::map<std::string, std::string>> serial;
  {
    TestServer ref("", l, 16);
    for (const auto& [path, body] : requests) {
      const auto r = ref.client().Post(path, body, "application/json");
      ASSERT_TRUE(r);
      ASSERT_EQ(r->status, 200) << r->body;
      serial.push_back(images(path, r));
    }
  }
  TestServer s("", l, 8);
  constexpr int kRequests = 40;
  std::vector<int> status(kRequests, -1);
  std::vector<std::map<std::string, std::string>> answer(kRequests);
  std::vector<std::string> error(kRequests);
  std::vector<std::thread> threads;
  for (int i = 0; i < kRequests; ++i)
    threads.emplace_back([&, i] {
      const auto& [path, body] = requests[i % requests.size()];
      const auto r = s.client().Post(path, body, "application/json");
      if (!r) return;
      status[i] = r->status;
      if (r->status == 200) answer[i] = images(path, r);
      else error[i] = r->body;
    });
  for (auto& t : threads) t.join();
  int ok = 0;
  for (int i = 0; i < kRequests; ++i) {
    if (status[i] == 200) {
      ++ok;
      EXPECT_TRUE(answer[i] == serial[i % requests.size()]) << "request " << i << " got other images";
    } else {
      EXPECT_EQ(status[i], 503) << "request " << i << ": " << error[i];
    }
  }
  EXPECT_GT(ok, 0);
  const auto after = s.client().Get("/api/models");
  ASSERT_TRUE(after);
  EXPECT_EQ(after->status, 200);
}

// Run without the frame cache (every request renders) and with it (requests
// share frames): either way each answer is the serial render of its body.
TEST_F(Serve, TwoHundredConcurrentRequestsAre200Or503AndMatchSerialRenders) {
  for (const std::size_t cache : {std::size_t{0}, std::size_t{64} << 20}) {
    shadelab::serve::ServeLimits l = small_limits();
    l.time_budget = std::chrono::milliseconds(60000);
    l.cache_bytes = cache;
    TestServer s("", l, 16);
    std::vector<std::string> bodies;
    for (const char* m : {"flat", "gouraud", "phong"})
      for (int shininess : {10, 40})
        bodies.push_back(scene_body(m, R"(, "shape": "sphere:0,0,0,1", "level": 10, "output": "heatmap")", shininess));
    for (const char* m : {"flat", "gouraud"}) bodies.push_back(scene_body(m));
    std::vector<std::string> serial;
    {
      // The references come from a server of their own, so the flood below
      // finds none of them in its cache.
      TestServer ref("", l, 16);
      for (const std::string& b : bodies) {
        const auto r = ref.client().Post("/api/render", b, "application/json");
        ASSERT_TRUE(r);
        ASSERT_EQ(r->status, 200) << r->body;
        serial.push_back(r->body);
      }
    }
    constexpr int kRequests = 200;
    std::vector<int> status(kRequests, -1);
    std::vector<std::string> body(kRequests);
    std::vector<std::thread> threads;
    for (int i = 0; i < kRequests; ++i)
      threads.emplace_back([&, i] {
        const auto r = s.client().Post("/api/render", bodies[i % bodies.size()], "application/json");
        if (r) status[i] = r->status, body[i] = r->body;
        else body[i] = "no answer: " + httplib::to_string(r.error());
      });
    for (auto& t : threads) t.join();
    std::map<int, int> counts;
    for (int i = 0; i < kRequests; ++i) {
      ++counts[status[i]];
      if (status[i] == 200) EXPECT_EQ(body[i], serial[i % bodies.size()]) << "request " << i << " got another image";
      else EXPECT_EQ(status[i], 503) << "request " << i << ": " << body[i];
    }
    EXPECT_EQ(counts[200] + counts[503], kRequests) << "some requests got no answer (-1) or another status";
    EXPECT_GT(counts[200], 0);
    std::cout << "[ INFO     ] 200 concurrent, cache " << cache << " bytes: " << counts[200] << " x 200, " << counts[503]
              << " x 503\n";
    const auto after = s.client().Get("/api/models");
    ASSERT_TRUE(after);
    EXPECT_EQ(after->status, 200);
  }
}

namespace {

// `shadelab serve ARGS` as a child process; the first stdout line is read.
struct Child {
  pid_t pid = -1;
  int out = -1, err = -1;
  std::string first_line;
  explicit Child(const std::vector<std::string>& args) {
    int o[2], e[2];
    if (pipe(o) != 0 || pipe(e) != 0) return;
    pid = fork();
    if (pid == 0) {
      dup2(o[1], 1);
      dup2(e[1], 2);
      close(o[0]), close(e[0]);
      std::vector<char*> argv{const_cast<char*>(SHADELAB_CLI)};
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(SHADELAB_CLI, argv.data());
      _exit(127);
    }
    close(o[1]), close(e[1]);
    out = o[0], err = e[0];
    char c;
    while (read(out, &c, 1) == 1 && c != '\n') first_line += c;
  }
  int port() const {
    const auto colon = first_line.rfind(':');
    return colon == std::string::npos ? -1 : std::atoi(first_line.c_str() + colon + 1);
  }
  std::string read_err() const {
    std::string s;
    char buf[512];
    ssize_t n;
    while ((n = read(err, buf, sizeof buf)) > 0) s.append(buf, static_cast<std::size_t>(n));
    return s;
  }
  // The exit status within `seconds`, or -1 (then the child is killed).
  int wait_exit(int seconds) {
    for (int i = 0; i < seconds * 20; ++i) {
      int st = 0;
      if (waitpid(pid, &st, WNOHANG) == pid) return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    return -1;
  }
  ~Child() {
    if (out >= 0) close(out);
    if (err >= 0) close(err);
  }
};

}  // namespace

TEST(ServeProcess, SigtermAndSigintStopTheServerCleanly) {
  for (int sig : {SIGTERM, SIGINT}) {
    Child child({"serve", "--port", "0", "--threads", "1"});
    ASSERT_GT(child.pid, 0);
    EXPECT_NE(child.first_line.find("http://127.0.0.1:"), std::string::npos) << child.first_line;
    ASSERT_GT(child.port(), 0) << child.first_line;
    httplib::Client c("127.0.0.1", child.port());
    const auto r = c.Post("/api/render", scene_body("phong"), "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    kill(child.pid, sig);
    EXPECT_EQ(child.wait_exit(20), 0) << "signal " << sig;
    EXPECT_NE(child.read_err().find("stopped"), std::string::npos);
    EXPECT_FALSE(httplib::Client("127.0.0.1", child.port()).Get("/api/models")) << "still answering after the signal";
  }
}

// The server keeps what a request frees for the next (reuse_freed_memory.h):
// once warm, a state's buffers are the last state's pages, not fresh ones.
// Two states in turn (a slider moved back and forth), so the frames come
// from the cache, which then does not grow, and what a state allocates
// (diffs, heatmaps, the panels' bytes, the answer) is all freed before the
// next (docs/serve.md, "Latency", has the counts with and without).
// AddressSanitizer replaces malloc (its quarantine keeps freed blocks out of
// use on purpose), so the test means nothing there.
TEST(ServeProcess, AStateReusesTheMemoryOfTheOneBefore) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's allocator does not reuse freed memory at once";
#endif
  Child child({"serve", "--port", "0", "--threads", "2"});
  ASSERT_GT(child.pid, 0);
  ASSERT_GT(child.port(), 0) << child.first_line;
  httplib::Client c("127.0.0.1", child.port());
  c.set_read_timeout(60, 0);
  c.set_keep_alive(true);  // as the page: one connection
  auto minor_faults = [&] {
    std::ifstream stat("/proc/" + std::to_string(child.pid) + "/stat");
    const std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    std::istringstream fields(text.substr(text.rfind(')') + 2));
    std::string f;
    for (int field = 3; field <= 10; ++field) fields >> f;  // field 10: minflt
    return std::stoll(f);
  };
  auto state = [&](int shininess) {
    json j = json::parse(scene_body("flat", R"(, "shape": "sphere:0,0,0,1", "level": 16, "panels": [{"mode": "flat"},
        {"mode": "gouraud"}, {"mode": "phong"}, {"output": "exact"}, {"mode": "flat", "output": "heatmap"},
        {"mode": "gouraud", "output": "heatmap"}, {"mode": "phong", "output": "heatmap"}])", shininess));
    j["image"] = {{"width", 240}, {"height", 180}};
    const auto r = c.Post("/api/panels", j.dump(), "application/json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
  };
  for (int i = 0; i < 4; ++i) state(10 + i % 2);  // warm: the first states allocate
  const long long before = minor_faults();
  constexpr int kStates = 6;
  for (int i = 0; i < kStates; ++i) state(10 + i % 2);
  const long long per_state = (minor_faults() - before) / kStates;
  EXPECT_LT(per_state, 50) << "page faults per state: the server touches fresh memory for each one";
  kill(child.pid, SIGTERM);
  EXPECT_EQ(child.wait_exit(20), 0);
}

TEST(ServeProcess, AnotherHostOnlyWhenAskedAndWithAWarning) {
  Child child({"serve", "--port", "0", "--host", "0.0.0.0", "--threads", "1"});
  ASSERT_GT(child.pid, 0);
  ASSERT_GT(child.port(), 0) << child.first_line;
  kill(child.pid, SIGTERM);
  EXPECT_EQ(child.wait_exit(20), 0);
  EXPECT_NE(child.read_err().find("warning: listening on 0.0.0.0, not loopback"), std::string::npos);
  const auto bad = run_shell("serve --port 70000");
  EXPECT_EQ(bad.code, 2) << bad.out;
  const auto missing = run_shell("serve --models /nonexistent/folder --port 0");
  EXPECT_EQ(missing.code, 3) << missing.out;
}
