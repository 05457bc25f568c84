// The panel built from the schema, run in a headless Dear ImGui context (no window, no GPU): every
// field of the render block gets a widget, and a choice the device refuses is drawn disabled.
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <imgui.h>
#include <nlohmann/json.hpp>

#include "io/scene_file.hpp"
#include "viewer/schema_panel.hpp"

using json = nlohmann::json;

namespace {

// One ImGui frame drawing schemaWidgets(prefix) into a window; returns the paths whyNot was asked
// about (every widget asks about its current value, a combo only while open about each choice).
std::set<std::string> drawOnce(json& doc, const std::string& prefix, bool* changed = nullptr) {
  std::set<std::string> asked;
  ImGui::NewFrame();
  ImGui::SetNextWindowSize(ImVec2(400, 4000));
  ImGui::Begin("panel");
  const auto why = [&](const std::string& path, const json&) {
    asked.insert(path);
    return std::string();
  };
  const bool c = moire::viewer::schemaWidgets(doc, moire::sceneFieldSchema(), prefix, why);
  if (changed) *changed = c;
  ImGui::End();
  ImGui::Render();
  return asked;
}

class HeadlessImgui : public ::testing::Test {
 protected:
  void SetUp() override {
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.DisplaySize = ImVec2(1280, 4000);
    io.DeltaTime = 1.0f / 60.0f;
    unsigned char* px = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&px, &w, &h);  // builds the atlas; no backend needed
  }
  void TearDown() override { ImGui::DestroyContext(); }
};

}  // namespace

TEST_F(HeadlessImgui, EveryRenderFieldHasAWidget) {
  // Every field that holds a scalar asks whyNot about its value; optional fields switched on so
  // their value widget is drawn (vectors and lists are edited as text or numbers and never ask).
  json doc = {{"gltf", "x.gltf"}};
  for (const auto& f : moire::sceneFieldSchema())
    if (f.path.rfind("render.", 0) == 0 && f.defaultJson.empty() && !f.required) {
      json v = f.names.empty() ? json(f.hasLo ? f.lo : 1.0) : json(f.names.front());
      if (f.type == moire::SceneFieldInfo::Type::Int) v = static_cast<int>(f.hasLo ? f.lo : 1.0);
      if (f.type == moire::SceneFieldInfo::Type::Vec2List) continue;
      // An optional vector (render.environment.probe_point) needs a vector value.
      if (f.type == moire::SceneFieldInfo::Type::Vec3) v = json::array({1.0, 1.0, 1.0});
      moire::viewer::jsonSet(doc, f.path, v);
    }
  const std::set<std::string> asked = drawOnce(doc, "render.");
  int scalars = 0;
  for (const auto& f : moire::sceneFieldSchema()) {
    if (f.path.rfind("render.", 0) != 0 || f.type == moire::SceneFieldInfo::Type::Vec2List)
      continue;
    ++scalars;
    EXPECT_TRUE(asked.count(f.path)) << f.path << " has no widget";
  }
  EXPECT_GT(scalars, 30) << "the render block has dozens of fields";
}

TEST_F(HeadlessImgui, JsonPathHelpers) {
  json doc = json::object();
  moire::viewer::jsonSet(doc, "render.aa.samples", 4);
  ASSERT_NE(moire::viewer::jsonAt(doc, "render.aa.samples"), nullptr);
  EXPECT_EQ(*moire::viewer::jsonAt(doc, "render.aa.samples"), 4);
  EXPECT_EQ(moire::viewer::jsonAt(doc, "render.aa.method"), nullptr);
  moire::viewer::jsonErase(doc, "render.aa.samples");
  EXPECT_EQ(moire::viewer::jsonAt(doc, "render.aa.samples"), nullptr);
  // The document the panel edits is the scene file the parser reads: a value set here parses.
  moire::viewer::jsonSet(doc, "gltf", "x.gltf");
  moire::viewer::jsonSet(doc, "render.aa.method", "fsaa");
  EXPECT_EQ(moire::parseSceneFile(doc.dump(), "").settings.aa.method, moire::AaMethod::Fsaa);
}
