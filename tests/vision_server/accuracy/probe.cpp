// scratch probe (to be removed)
#include <opencv2/imgcodecs.hpp>
#include <cstdio>
#include "tests/vision_server/accuracy/sim_scenes.hpp"
using namespace cleaning::vision::simscene;
int main(int argc, char** argv) {
  SceneSpec s;
  s.flo = true;
  s.flo_x = 4 + (argc > 2 ? atof(argv[2]) : 0.0);
  s.flo_y = 1 + (argc > 1 ? atof(argv[1]) : 1.5);
  s.flo_heading_deg = argc > 3 ? atof(argv[3]) : 30;
  s.boxes.push_back({5.2, 3.0, 0.6, 0.4, 20, 0.8, "cabinets"});
  s.boxes.push_back({3.4, 2.2, 0.25, 0.18, 10, 0.04, "books"});
  s.piles.push_back({3.5, 1.9, 40, 0.05});
  s.piles.push_back({4.6, 2.6, 40, 0.05});
  auto w = make_world(s);
  cv::Mat img;
  const int joh = w->robotIndex("joh");
  w->renderCamera(joh, img);
  cv::imwrite("/tmp/vsrv_probe.png", img);
  auto rp = relative_pose(*w, joh, w->robotIndex("flo"));
  std::printf("flo rel %.3f %.3f %.3f\n", rp.x, rp.y, rp.heading);
  return 0;
}
