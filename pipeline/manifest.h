#pragma once
// The batch manifest (echoloc-manifest/1, ../FORMATS.md "Manifest"): a list of jobs, each a
// map, a log and the window and stride of its segments, that `echoloc batch --manifest` runs
// as one batch (spread over the ranks of an MPI job like a single log's segments).
#include <string>
#include <string_view>
#include <vector>

namespace echoloc {

struct ManifestJob {
  std::string name;      // output file stem: DIR/<name>.jsonl; letters, digits, '.', '_', '-'
  std::string map, log;  // paths as resolved: relative ones are taken from the manifest's folder
  int window = 1;        // W frames per segment (default 1: single scans)
  int stride = 1;        // S frames between segment ends (default 1)
};

struct Manifest {
  std::vector<ManifestJob> jobs;  // at least one, names unique
};

// Strict reader with the one-line messages of the map and log readers: InputError
// "<source>: <where>: <problem>" (where as "job 2") for malformed JSON, a wrong format, a
// key it does not know (a manifest is written by hand: a misspelt key is an error, not a
// default), a wrong type, a window or stride below 1, a bad or repeated name, and a map or log
// file that does not exist. `folder` is where relative paths start ("" for the current one).
Manifest parse_manifest(std::string_view text, const std::string& source, const std::string& folder);
Manifest read_manifest(const std::string& path);

}  // namespace echoloc
