// A results database, opened as `vigo table` opens it (ResultStore::openReadOnly, every
// episode, Table II) and as `vigo merge` reads a shard (mergeStores into a fresh output).
#include "fuzz_common.h"
#include "results/result_store.h"
#include "results/results_table.h"

namespace fs = std::filesystem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path dir = vigo::fuzz::workspace().root;
  const fs::path in = dir / "in.sqlite", out = dir / "out.sqlite";
  for (const fs::path& db : {in, out})
    for (const char* suffix : {"", "-journal", "-wal", "-shm"}) fs::remove(db.string() + suffix);
  vigo::fuzz::writeFile(in, vigo::fuzz::asText(data, size));
  vigo::fuzz::acceptOrRefuse([&] {
    try {
      const vigo::ResultStore store = vigo::ResultStore::openReadOnly(in);
      (void)vigo::formatMarkdown(vigo::computeResultsTable(store.episodes(false), true));
    } catch (const vigo::StoreError&) {
    }
  });
  return vigo::fuzz::acceptOrRefuse([&] {
    try {
      vigo::mergeStores(out, {in});
    } catch (const vigo::StoreError&) {
    }
  });
}
