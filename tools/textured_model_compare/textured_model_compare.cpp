// textured_model_compare: the indoor paper's Figs. 9-10 comparison on simulated data. Renders a
// textured_model output folder and the simulator's true world from the same pinhole pose and
// writes both side by side, with the mean absolute pixel difference over the pixels the model
// covers (all of them, and the plane segments alone).
//
//   textured_model_compare WORLD MODEL_DIR OUT_DIR "x y z yaw pitch roll" [W H HFOV]
//
// Exit codes: 0 ok, 2 usage, 3 bad data.

// Both plugins' cores by path (a tool, like a test, may link any core).
#include "sim_world/render.h"
#include "sim_world/scene.h"
#include "sim_world/world_parser.h"
#include "textured_model/model.h"
#include "textured_model/render.h"

#include <strata/errors.h>
#include <strata/params.h>

#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

namespace sim = strata::sim_world;
namespace txm = strata::textured_model;

int main(int argc, char** argv) {
  if (argc != 5 && argc != 8) {
    std::cerr << "usage: " << argv[0]
              << " WORLD MODEL_DIR OUT_DIR \"x y z yaw_deg pitch_deg roll_deg\" [WIDTH HEIGHT "
                 "HFOV_DEG]\n";
    return 2;
  }
  try {
    const auto pv = strata::parse::reals(argv[4], 6);
    if (!pv) {
      std::cerr << "pose must be 'x y z yaw_deg pitch_deg roll_deg', got '" << argv[4] << "'\n";
      return 2;
    }
    int w = 640, h = 480;
    double hfov = 90;
    if (argc == 8) {
      const auto iw = strata::parse::integer(argv[5]), ih = strata::parse::integer(argv[6]);
      const auto fv = strata::parse::real(argv[7]);
      if (!iw || !ih || !fv || *iw < 8 || *ih < 8 || *fv <= 0 || *fv >= 180) {
        std::cerr << "WIDTH HEIGHT HFOV must be integers >= 8 and a field of view in (0, 180)\n";
        return 2;
      }
      w = static_cast<int>(*iw), h = static_cast<int>(*ih), hfov = *fv;
    }
    const double d = M_PI / 180.0;
    const mrpt::poses::CPose3D pose((*pv)[0], (*pv)[1], (*pv)[2], (*pv)[3] * d, (*pv)[4] * d,
                                    (*pv)[5] * d);
    const sim::Scene scene(sim::loadWorld(argv[1]));
    const txm::Model model = txm::loadModel(argv[2]);
    const cv::Mat grey(4, 4, CV_8UC3, cv::Scalar(128, 128, 128));

    txm::RenderCamera cam;
    cam.width = w, cam.height = h, cam.hfovDeg = hfov, cam.pose = pose;
    const txm::Rendering ours = txm::renderQuads(txm::modelQuads(model, grey), cam);
    // The segments alone: which pixels show a plane segment (not floor or ceiling).
    txm::Model segmentsOnly = model;
    segmentsOnly.floor.texture = cv::Mat();
    segmentsOnly.ceiling.texture = cv::Mat();
    const txm::Rendering segs = txm::renderQuads(txm::modelQuads(segmentsOnly, grey), cam);
    cv::Mat segMask;
    cv::bitwise_and(segs.covered, ours.covered, segMask);
    // Segment pixels where the segment is the nearest surface of the model.
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (segMask.at<unsigned char>(y, x) &&
            segs.image.at<cv::Vec3b>(y, x) != ours.image.at<cv::Vec3b>(y, x))
          segMask.at<unsigned char>(y, x) = 0;

    const cv::Mat truth =
        sim::renderPinhole(scene, pose, w, h, hfov, 100.0).asCvMat<cv::Mat>(mrpt::img::DEEP_COPY);
    const double all = txm::meanAbsDifference(ours.image, truth, ours.covered);
    const double onSegments = txm::meanAbsDifference(ours.image, truth, segMask);
    std::filesystem::create_directories(argv[3]);
    const std::string out = argv[3];
    cv::Mat both;
    cv::hconcat(ours.image, truth, both);
    if (!cv::imwrite(out + "/model.png", ours.image) || !cv::imwrite(out + "/sim.png", truth) ||
        !cv::imwrite(out + "/side_by_side.png", both)) {
      std::cerr << "cannot write PNGs into " << out << "\n";
      return 2;
    }
    const double cover = cv::countNonZero(ours.covered) / double(w * h);
    std::printf("pose %s: model covers %.1f %% of the view\n", argv[4], 100 * cover);
    std::printf("mean |model - simulator| over covered pixels: %.2f grey levels\n", all);
    std::printf("mean |model - simulator| over segment pixels (%d px): %.2f grey levels\n",
                cv::countNonZero(segMask), onSegments);
    std::printf("wrote %s/side_by_side.png (model left, simulator right)\n", out.c_str());
    return 0;
  } catch (const strata::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
