// traverse bag reindex IN [--out OUT]: rewrite a damaged or unindexed bag.
#include <ostream>

#include "cli/Command.hpp"
#include "io/bag/BagInfoFormat.hpp"

namespace traverse::cli {
namespace {

int runBag(const Args& args, Context& ctx) {
  const auto& pos = args.positional();
  if (pos.empty()) return fail(ctx, "bag", "give an action: reindex", kExitUsage);
  if (pos[0] != "reindex") {
    return fail(ctx, "bag", "unknown action '" + pos[0] + "' (actions: reindex)", kExitUsage);
  }
  if (pos.size() != 2) return fail(ctx, "bag reindex", "give exactly one BAG", kExitUsage);
  const std::string in = pos[1];
  const std::string out = args.value("out").value_or(in);
  if (auto st = reindexBag(in, out, ctx.progress); !st) {
    return fail(ctx, "bag reindex", st.error().message);
  }
  auto text = describeBag(out, Progress::none());
  if (!text) return fail(ctx, "bag reindex", text.error().message);
  ctx.out << "reindexed '" << in << "' into '" << out << "'\n" << *text;
  if (!text->empty() && text->back() != '\n') ctx.out << '\n';
  return kExitOk;
}

}  // namespace

std::vector<Command> bagCommands() {
  Command bag;
  bag.name = "bag";
  bag.summary = "bag maintenance: reindex a damaged or unindexed recording";
  bag.help =
      "Usage: traverse bag reindex BAG [--out OUT]\n\n"
      "Reads every readable record of BAG by scanning it (a recording cut by a crash, an\n"
      "index that is missing, garbage in the middle) and writes a valid indexed bag.\n"
      "  --out OUT   write the repaired bag here (default: replace BAG; the original is\n"
      "              replaced only after the new file is complete)\n";
  bag.flags.options = {"out"};
  bag.run = runBag;
  return {bag};
}

}  // namespace traverse::cli
