#pragma once
// Sharded collection: collect --shard I/N --out PARTDIR records its episodes (i mod N = I, each with
// its unsharded seed) and writes them as they were recorded: PARTDIR/part.json (the manifest),
// episodes.json (each episode's index, task, seed, rows and counts) and the rows' arrays (.npy, the
// episodes one after another). merge joins the parts into the dataset the unsharded command writes.
#include <filesystem>
#include <vector>

#include "common/shard_parts.h"
#include "engine/lab/collect/collector.h"

namespace set {

// What a collection is made from: the flags that shape it, the configs and the source revision.
nlohmann::json collect_manifest(const CollectOptions& options, const std::filesystem::path& root);

void write_collect_part(const std::filesystem::path& dir, const CollectOptions& options,
                        const std::vector<EpisodeRecording>& recordings, double seconds,
                        const std::filesystem::path& root);

// The options the parts were collected with (the manifest's flags over configs/collect.json's
// design), checked against this source tree; throws PartError naming what differs.
CollectOptions collect_options_of(const Parts& parts, const std::filesystem::path& root);
// The parts joined into the dataset the unsharded collect writes, byte for byte, committed through
// writer: the rows are copied from the parts' files one episode at a time (what is held is every
// episode's entry of episodes.json and one episode's rows). Throws PartError naming a part whose
// files do not agree (a missing, doubled or foreign episode, a truncated or mismatched array).
void merge_collect_parts(const Parts& parts, const CollectOptions& options, const CollectSetup& setup,
                         DatasetWriter& writer);

}  // namespace set
