// `echoloc batch`: every segment of a log (--map, --log) or of every job of a manifest
// (--manifest, pipeline/manifest.h) relocated, one JSON line each, spread over the ranks of an
// MPI job when there is one (cli/distribute.h). Files are written whole or not at all: to a
// temporary name beside them, renamed when the last line is in.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <ostream>
#include <string>
#include <unistd.h>
#include <vector>

#include <boost/program_options.hpp>

#include "cli/command.h"
#include "cli/config_file.h"
#include "cli/defaults.h"
#include "cli/distribute.h"
#include "cli/options.h"
#include "cli/progress.h"
#include "geometry/errors.h"
#include "pipeline/batch.h"
#include "pipeline/manifest.h"

namespace echoloc {
namespace po = boost::program_options;
namespace {

namespace fs = std::filesystem;

// A file that appears under its name only when commit() is called: written to
// "<name>.partial-<pid>" beside it, renamed then, and removed if it never is.
class WholeFile {
 public:
  explicit WholeFile(std::string path)
      : path_(std::move(path)), temp_(path_ + ".partial-" + std::to_string(::getpid())) {
    std::error_code ec;
    if (fs::is_directory(path_, ec)) throw InputError(path_ + ": cannot open for writing: is a directory");
    out_.open(temp_, std::ios::binary);
    if (!out_) throw InputError(path_ + ": cannot open for writing");
  }
  ~WholeFile() {
    if (!committed_) {
      out_.close();
      std::error_code ec;
      fs::remove(temp_, ec);
    }
  }
  std::ostream& stream() { return out_; }
  void commit() {
    out_.close();
    if (!out_) throw InputError(path_ + ": write failed");
    std::error_code ec;
    fs::rename(temp_, path_, ec);
    if (ec) throw InputError(path_ + ": cannot write: " + ec.message());
    committed_ = true;
  }

 private:
  std::string path_, temp_;
  std::ofstream out_;
  bool committed_ = false;
};

// One log's segments, with what every rank loads once for them.
struct Job {
  std::string out;  // the output file, "-" for stdout
  FeatureMap map;
  SonarLog log;
  std::unique_ptr<SegmentRelocator> relocator;  // refers to map: a Job does not move
  std::vector<SegmentSpan> spans;
  int offset = 0;  // the index of its first segment among all jobs'
};

// "<solutions> <elapsed ms>\n<the Result line>": what a rank sends rank 0 for one segment.
std::string task_result(const Job& job, int k) {
  const BatchLine line = batch_line(*job.relocator, job.map, job.log, job.spans[k]);
  return std::to_string(line.solutions) + " " + std::to_string(line.elapsed_ms) + "\n" + line.json;
}

}  // namespace

int batch(const std::vector<std::string>& args, Context& ctx) {
  RelocationOptions ro;
  po::options_description desc("echoloc batch");
  // clang-format off
  desc.add_options()("map", po::value<std::string>(), "feature map (echoloc-map/1)")
      ("log", po::value<std::string>(), "sonar log (echoloc-log/1)")
      ("window", defaulted(1), "W: frames per segment (1: single scans)")
      ("stride", defaulted(1), "S: frames between segment ends")
      ("manifest", po::value<std::string>(), "instead of --map and --log: the jobs of this echoloc-manifest/1 file, each written to DIR/<name>.jsonl")
      ("out", defaulted(std::string("-")), "JSON Lines output file, - for stdout (with --manifest: the folder DIR)");
  // clang-format on
  desc.add(progress_options());
  desc.add(ro.describe());
  desc.add(config_option({"relocation"}));
  po::variables_map vm;
  if (!parse("echoloc batch (--map M --log L [--window W] [--stride S] | --manifest M.json) [--out F] [options]", desc,
             args, vm, ctx))
    return 0;
  const int window = vm["window"].as<int>(), stride = vm["stride"].as<int>();
  const std::string out_path = vm["out"].as<std::string>();
  std::vector<std::unique_ptr<Job>> jobs;
  if (vm.count("manifest")) {
    if (vm.count("map") || vm.count("log")) throw UsageError("give --manifest or --map and --log, not both");
    if (!vm["window"].defaulted() || !vm["stride"].defaulted())
      throw UsageError("with --manifest, each job gives its own window and stride");
    if (out_path == "-") throw UsageError("--manifest needs --out DIR (a folder for the jobs' files)");
    const std::string manifest_path = vm["manifest"].as<std::string>();
    const Manifest manifest = read_manifest(manifest_path);
    for (std::size_t i = 0; i < manifest.jobs.size(); ++i) {
      const ManifestJob& mj = manifest.jobs[i];
      auto job = std::make_unique<Job>();
      job->out = (fs::path(out_path) / (mj.name + ".jsonl")).string();
      job->map = read_map(mj.map);
      job->log = read_log(mj.log);
      const int frames = static_cast<int>(job->log.frames.size());
      if (mj.window > frames)
        throw InputError(manifest_path + ": job " + std::to_string(i) + ": window " + std::to_string(mj.window) +
                         " exceeds the log's " + std::to_string(frames) + " frames");
      job->spans = segment_spans(frames, mj.window, mj.stride);
      job->relocator = std::make_unique<SegmentRelocator>(job->map, ro.config(vm, job->log), ro.segment());
      jobs.push_back(std::move(job));
    }
    if (output_rank()) {
      std::error_code ec;
      fs::create_directories(out_path, ec);
      if (ec || !fs::is_directory(out_path)) throw InputError(out_path + ": cannot create the folder");
    }
  } else {
    if (window < 1) throw UsageError("--window must be at least 1");
    if (stride < 1) throw UsageError("--stride must be at least 1");
    auto job = std::make_unique<Job>();
    job->out = out_path;
    job->map = read_map(required(vm, "map"));
    job->log = read_log(required(vm, "log"));
    const int frames = static_cast<int>(job->log.frames.size());
    if (window > frames)
      throw UsageError("--window " + std::to_string(window) + " exceeds the log's " + std::to_string(frames) +
                       " frames");
    job->spans = segment_spans(frames, window, stride);
    job->relocator = std::make_unique<SegmentRelocator>(job->map, ro.config(vm, job->log), ro.segment());
    jobs.push_back(std::move(job));
  }
  std::vector<int> job_of;  // task index -> job
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    jobs[j]->offset = static_cast<int>(job_of.size());
    job_of.insert(job_of.end(), jobs[j]->spans.size(), static_cast<int>(j));
  }
  const int total = static_cast<int>(job_of.size());

  // Rank 0 (or the only process): the lines in order, each job's file renamed when complete.
  Progress progress(ctx.err, "batch", verbosity(vm), is_terminal(ctx.err));
  std::unique_ptr<WholeFile> file;  // the current job's; the first opened before any work
  if (output_rank() && jobs[0]->out != "-") file = std::make_unique<WholeFile>(jobs[0]->out);
  const auto sink = [&](int index, std::string&& result) {
    const Job& job = *jobs[job_of[index]];
    const int k = index - job.offset;
    if (k == 0 && job.out != "-" && !file) file = std::make_unique<WholeFile>(job.out);
    std::ostream& out = job.out == "-" ? ctx.out : file->stream();
    const std::size_t newline = result.find('\n');
    out.write(result.data() + newline + 1, static_cast<std::streamsize>(result.size() - newline - 1)) << "\n";
    if (!out) throw InputError((job.out == "-" ? std::string("-") : job.out) + ": write failed");
    int solutions = 0;
    double ms = 0;
    std::sscanf(result.c_str(), "%d %lf", &solutions, &ms);
    const SegmentSpan& span = job.spans[k];
    progress.step(index + 1, total,
                  "frames " + std::to_string(span.first) + ".." + std::to_string(span.last) + ": " +
                      std::to_string(solutions) + " solutions, " + std::to_string(std::lround(ms)) + " ms");
    if (k + 1 == static_cast<int>(job.spans.size()) && file) {
      file->commit();
      file.reset();
    }
  };
  distribute(
      total, [&](int index) { return task_result(*jobs[job_of[index]], index - jobs[job_of[index]]->offset); }, sink);
  if (!output_rank()) return 0;
  progress.finish();
  if (!ctx.out.flush()) throw InputError("-: write failed");
  return 0;
}

}  // namespace echoloc
