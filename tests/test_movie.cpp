// --movie (docs/output-format.md, "movie.ogv"): the pictures' times, and a movie written by the
// fracviz binary decoded by FFmpeg's libavformat and libavcodec, which know nothing of VTK.
#include "render/FrameMovie.hpp"
#include "RunFracviz.hpp"
#include "TempDir.hpp"

#include <catch2/catch.hpp>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/log.h>
}

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using fracviz::render::uniformTimeFrames;

namespace {

const fs::path sourceDir = FRACVIZ_SOURCE_DIR;

// What a decoder sees in a movie file.
struct Decoded {
  std::string codec;
  int width = 0, height = 0;
  double rate = 0;                     // pictures per second
  std::vector<std::uint64_t> pictures;  // a checksum of each decoded picture's luma plane
};

Decoded decode(const fs::path& file) {
  // FFmpeg's Ogg demuxer warns of every page holding more than one picture, as libtheora's own
  // example muxer (which VTK's follows) writes them; the pictures decode all the same.
  av_log_set_level(AV_LOG_ERROR);
  Decoded out;
  AVFormatContext* format = nullptr;
  INFO(file.string());
  REQUIRE(avformat_open_input(&format, file.c_str(), nullptr, nullptr) == 0);
  REQUIRE(avformat_find_stream_info(format, nullptr) >= 0);
  const AVCodec* codec = nullptr;
  const int stream = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
  REQUIRE(stream >= 0);
  REQUIRE(codec != nullptr);
  CHECK(format->nb_streams == 1);
  out.codec = codec->name;
  out.rate = av_q2d(format->streams[stream]->r_frame_rate);
  AVCodecContext* context = avcodec_alloc_context3(codec);
  REQUIRE(avcodec_parameters_to_context(context, format->streams[stream]->codecpar) >= 0);
  REQUIRE(avcodec_open2(context, codec, nullptr) == 0);
  out.width = context->width;
  out.height = context->height;
  AVPacket* packet = av_packet_alloc();
  AVFrame* picture = av_frame_alloc();
  const auto receive = [&] {
    while (avcodec_receive_frame(context, picture) == 0) {
      std::uint64_t sum = 1469598103934665603ull;  // FNV-1a over the luma plane
      for (int y = 0; y < picture->height; ++y)
        for (int x = 0; x < picture->width; ++x)
          sum = (sum ^ picture->data[0][y * picture->linesize[0] + x]) * 1099511628211ull;
      out.pictures.push_back(sum);
    }
  };
  while (av_read_frame(format, packet) >= 0) {
    if (packet->stream_index == stream) {
      CHECK(avcodec_send_packet(context, packet) == 0);
      receive();
    }
    av_packet_unref(packet);
  }
  avcodec_send_packet(context, nullptr);  // drain
  receive();
  av_frame_free(&picture);
  av_packet_free(&packet);
  avcodec_free_context(&context);
  avformat_close_input(&format);
  return out;
}

}  // namespace

TEST_CASE("a movie samples the run at evenly spaced times, each the frame nearest in time", "[movie]") {
  // Three event frames at t = 1: a sample there shows the first of them, the state at that time.
  const std::vector<double> times{0, 1, 1, 1, 2, 3, 10};
  // t = 0, 2.5, 5, 7.5, 10: 2.5 lies between 2 and 3 (the earlier), 5 and 7.5 nearer 3 and 10.
  CHECK(uniformTimeFrames(times, 5) == std::vector<std::size_t>{0, 4, 5, 6, 6});
  CHECK(uniformTimeFrames(times, 11) == std::vector<std::size_t>{0, 1, 4, 5, 5, 5, 5, 6, 6, 6, 6});
  CHECK(uniformTimeFrames({0, 1, 1, 2}, 3) == std::vector<std::size_t>{0, 1, 3});
  CHECK(uniformTimeFrames(times, 1) == std::vector<std::size_t>{0});
  CHECK(uniformTimeFrames({}, 4).empty());
  CHECK(uniformTimeFrames({0.5}, 3) == std::vector<std::size_t>{0, 0, 0});
}

TEST_CASE("fracviz --movie writes <variant>/movie.ogv, which decodes to the expected pictures", "[movie]") {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  const std::string scene = (sourceDir / "tests" / "scenes" / "box3d.json").string();
  const auto run = [&](std::vector<std::string> args) {
    args.insert(args.begin(), {scene, "-q", "--no-figures", "-o", out.string()});
    return fracviz_test::fracviz(args, tmp.path()).exitCode;
  };
  REQUIRE(run({"--movie", "--frame-size", "320x240"}) == 0);
  const fs::path movie = out / "base" / "movie.ogv";
  REQUIRE(fs::is_regular_file(movie));
  CHECK_FALSE(fs::exists(out / "base" / "movie.ogv.partial"));

  std::size_t frames = 0;
  for (const auto& e : fs::directory_iterator(out / "base" / "frames"))
    frames += e.path().filename().string().rfind("particles_", 0) == 0;
  REQUIRE(frames > fracviz::render::defaultMovieFrames);  // box3d: 201 frames and 2 per collision

  const Decoded all = decode(movie);
  CHECK(all.codec == "theora");
  CHECK(all.width == 320);
  CHECK(all.height == 240);
  CHECK(all.rate == 25.0);
  CHECK(all.pictures.size() == fracviz::render::defaultMovieFrames);
  CHECK(all.pictures.front() != all.pictures.back());  // the spheres moved, the clock ran

  SECTION("--movie-frames sets the number of pictures; --draw-only draws it from the results") {
    REQUIRE(run({"--draw-only", "--movie", "--movie-frames", "12", "--frame-size", "330x250"}) == 0);
    const Decoded twelve = decode(movie);
    CHECK(twelve.pictures.size() == 12);
    CHECK(twelve.width == 330);  // not a multiple of 16: the encoder pads, the decoder crops
    CHECK(twelve.height == 250);
  }
  SECTION("a link where the movie is written is refused, not followed") {
    const fs::path precious = tmp.path() / "precious.txt";
    std::ofstream(precious) << "the user's own";
    fs::remove(movie);
    fs::create_symlink(precious, out / "base" / "movie.ogv.partial");
    CHECK(run({"--draw-only", "--movie"}) == 1);
    std::ifstream in(precious);
    std::string text;
    std::getline(in, text);
    CHECK(text == "the user's own");
    CHECK(fs::is_symlink(out / "base" / "movie.ogv.partial"));
    CHECK_FALSE(fs::exists(movie));
  }
}
