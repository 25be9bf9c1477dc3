// g2u glove: pair the operator's glove (a new key for its firmware), show or remove the pairing
// (docs/security.md, "Glove keys").
#include <cstdio>
#include <filesystem>

#include "app/cli.hpp"
#include "app/commands.hpp"
#include "app/files.hpp"
#include "app/glove_pairing.hpp"
#include "g2u_fw/frame_encoder.hpp"

namespace g2u::app {

namespace {

constexpr const char* kUsage = R"(usage: g2u glove pair --glove ID [--force] [--key-out FILE] [OPTIONS]
       g2u glove status [OPTIONS]
       g2u glove unpair [OPTIONS]

Authenticated glove frames (docs/security.md). `pair` makes a new random key for glove ID and keeps it
in the operator's profile (DATA_DIR/pairing-OPERATOR.json, mode 0600); from then on `g2u serve` for
that operator obeys only frames of that glove signed with the key. The key is printed once, for the
glove's firmware (idf.py menuconfig: Glove2UAV > Glove key) or `g2u glove-sim --key-file`. Pairing
again with --force replaces the key (rotation): the old key stops working at the next start
of g2u serve. `status` shows
the pairing without the key; `unpair` removes it (frames are then not authenticated).

options:
  --glove ID         the glove's id, as its firmware sends it (1..16 of [A-Za-z0-9_.-])
  --force            replace an existing pairing (a new key)
  --key-out FILE     also write the key to FILE (mode 0600), for g2u glove-sim --key-file
  --data-dir DIR     where profiles are kept (default as g2u serve: $G2U_DATA_DIR, else
                     $XDG_DATA_HOME/g2u, else ~/.local/share/g2u)
  --operator NAME    whose profile (default "default")
)";

int pair(const Cli& cli, const std::string& path) {
  const auto glove = cli.get("--glove");
  if (!glove) throw UsageError("pair needs --glove ID");
  if (!fw::valid_glove_id(glove->c_str()))
    throw UsageError("--glove: '" + *glove + "' is not 1..16 characters of [A-Za-z0-9_.-]");
  if (const auto old = load_pairing(path); old && !cli.flag("--force")) {
    std::fprintf(stderr,
                 "g2u glove: already paired with %s (%s); --force makes a new key (the old one stops "
                 "working when g2u serve next starts)\n",
                 old->glove_id.c_str(), path.c_str());
    return kExitFailure;
  }
  GlovePairing p;
  p.glove_id = *glove;
  p.key = generate_glove_key();
  save_pairing(path, p);
  const std::string hex = glove_key_hex(p.key);
  if (const auto out = cli.get("--key-out")) write_secret_file(*out, hex + "\n");
  std::printf("paired glove %s: %s\n", p.glove_id.c_str(), path.c_str());
  std::printf("key (put it in the glove's firmware; it is not shown again):\n%s\n", hex.c_str());
  if (const auto out = cli.get("--key-out")) std::printf("key written to %s (mode 0600)\n", out->c_str());
  return kExitOk;
}

int status(const std::string& path) {
  const auto p = load_pairing(path);
  if (!p) {
    std::printf("not paired (%s absent): glove frames are not authenticated\n", path.c_str());
    return kExitOk;
  }
  std::printf("paired with glove %s (%s)\n", p->glove_id.c_str(), path.c_str());
  if (p->resume)
    std::printf("resumes after boot %u seq %u\n", static_cast<unsigned>(p->resume->boot),
                static_cast<unsigned>(p->resume->seq));
  return kExitOk;
}

int unpair(const std::string& path) {
  if (!std::filesystem::remove(path)) {
    std::printf("not paired (%s absent)\n", path.c_str());
    return kExitOk;
  }
  std::printf("unpaired: %s removed; glove frames are no longer authenticated\n", path.c_str());
  return kExitOk;
}

}  // namespace

int run_glove(const Args& args) {
  const Cli cli(args, {"--glove", "--key-out", "--data-dir", "--operator"}, {"--force"});
  if (cli.help()) {
    std::fputs(kUsage, stdout);
    return kExitOk;
  }
  if (cli.positional().size() != 1) throw UsageError("expected one of pair, status, unpair");
  const std::string& action = cli.positional().front();
  const std::string path =
      pairing_path(cli.get_or("--data-dir", default_data_dir()), cli.get_or("--operator", "default"));
  if (action == "pair") return pair(cli, path);
  if (cli.get("--glove") || cli.get("--key-out") || cli.flag("--force"))
    throw UsageError("--glove, --key-out and --force are for pair");
  if (action == "status") return status(path);
  if (action == "unpair") return unpair(path);
  throw UsageError("unknown action '" + action + "' (pair, status, unpair)");
}

}  // namespace g2u::app
