#include <gtest/gtest.h>

#include "botgui/input.hpp"

using namespace botlab::gui;

TEST(ViewerInput, EveryLayerKeyTogglesItsLayer) {
  ViewerInput in;
  ViewTransform v(400, 300, 0, 0, 50);
  for (const auto& t : layer_toggles()) {
    Layers l;
    const bool before = l.*(t.flag);
    in.on_key(t.key, &l, &v);
    EXPECT_NE(l.*(t.flag), before) << t.name;
    in.on_key(t.key, &l, &v);
    EXPECT_EQ(l.*(t.flag), before) << t.name;
  }
}

TEST(ViewerInput, KeysForQuitClearHelpAndNothing) {
  ViewerInput in;
  ViewTransform v(400, 300, 0, 0, 50);
  Layers l;
  EXPECT_TRUE(in.on_key('q', &l, &v).quit);
  EXPECT_TRUE(in.on_key(kKeyEscape, &l, &v).quit);
  EXPECT_TRUE(in.on_key('c', &l, &v).clear_traces);
  EXPECT_FALSE(l.help);
  in.on_key('h', &l, &v);
  EXPECT_TRUE(l.help);
  const InputResult none = in.on_key(-1, &l, &v);  // waitKey timed out
  EXPECT_FALSE(none.quit || none.clear_traces || none.goal);
}

TEST(ViewerInput, ZoomKeysAndWheelStopAutoFitAndRRestoresIt) {
  ViewerInput in;
  ViewTransform v(400, 300, 0, 0, 50);
  Layers l;
  EXPECT_TRUE(in.auto_fit());
  in.on_key('+', &l, &v);
  EXPECT_DOUBLE_EQ(v.pixels_per_meter(), 62.5);
  EXPECT_FALSE(in.auto_fit());
  in.on_key('r', &l, &v);
  EXPECT_TRUE(in.auto_fit());
  in.on_mouse(MouseEvent::kWheel, 100, 100, -1.0, &v);
  EXPECT_DOUBLE_EQ(v.pixels_per_meter(), 50.0);
  EXPECT_FALSE(in.auto_fit());
}

TEST(ViewerInput, LeftDragPans) {
  ViewerInput in;
  ViewTransform v(400, 300, 0, 0, 100);
  in.on_mouse(MouseEvent::kLeftDown, 200, 150, 0, &v);
  in.on_mouse(MouseEvent::kMove, 250, 130, 0, &v);
  in.on_mouse(MouseEvent::kLeftUp, 250, 130, 0, &v);
  EXPECT_NEAR(v.center_x(), -0.5, 1e-12);   // world moved 50 px right: centre is 0.5 m left
  EXPECT_NEAR(v.center_y(), -0.2, 1e-12);   // moved 20 px up: centre 0.2 m down
  in.on_mouse(MouseEvent::kMove, 300, 300, 0, &v);  // no button: no pan
  EXPECT_NEAR(v.center_x(), -0.5, 1e-12);
}

TEST(ViewerInput, RightClickGivesAGoalAtTheCursorOnlyInsideTheView) {
  ViewerInput in;
  ViewTransform v(400, 300, 1.0, 1.0, 100);
  const InputResult r = in.on_mouse(MouseEvent::kRightDown, 300, 50, 0, &v);
  ASSERT_TRUE(r.goal);
  EXPECT_NEAR(r.goal->x, 2.0, 1e-12);
  EXPECT_NEAR(r.goal->y, 2.0, 1e-12);
  EXPECT_TRUE(in.cursor().inside);
  EXPECT_FALSE(in.on_mouse(MouseEvent::kRightDown, 450, 50, 0, &v).goal);  // over the side panel
  EXPECT_FALSE(in.cursor().inside);
}

TEST(ViewerInput, HelpListsEveryLayerKey) {
  const auto lines = help_lines();
  for (const auto& t : layer_toggles()) {
    bool found = false;
    for (const auto& l : lines) found |= l.find(std::string("  ") + t.key + "  toggle " + t.label) != std::string::npos;
    EXPECT_TRUE(found) << t.name;
  }
}

TEST(ViewerInput, ArrowKeysPanInGtkAndQtCodes) {
  ViewerInput in;
  ViewTransform v(400, 300, 0, 0, 100);
  Layers l;
  in.on_key(kKeyRight, &l, &v);
  const double after_gtk = v.center_x();
  EXPECT_GT(after_gtk, 0.0);  // the view moves right
  in.on_key(0x01000014, &l, &v);  // Qt::Key_Right
  EXPECT_GT(v.center_x(), after_gtk);
}

TEST(ViewerInput, WheelCanBeLeftToTheWindow) {
  InputParams p;
  p.wheel_zooms = false;
  ViewerInput in(p);
  ViewTransform v(400, 300, 0, 0, 50);
  in.on_mouse(MouseEvent::kWheel, 100, 100, 1.0, &v);
  EXPECT_DOUBLE_EQ(v.pixels_per_meter(), 50.0);
  EXPECT_TRUE(in.auto_fit());
}
