#pragma once
// Private to the kernel's IO: what the importer's child process (child_process_call.hpp)
// sends back, as bytes: either the imported scene (its flat arrays, every field of Scene) with
// the warnings the import counted, or the error the import threw (its kind and message).
// Both ends are the same binary, so the encoding is native (no versioning, no byte order).
// The skin weights travel as the file's influence lists, not normalised: SkinWeights can only
// be built by from_lists, which divides every vertex's weights by their sum, so building it
// from already normalised weights would change their last bits. Built from the same lists, the
// weights are those of an import in this process, bit for bit.
#include <ccm/core/scene.hpp>
#include <ccm/core/skin_weights.hpp>
#include <ccm/core/warnings.hpp>
#include <functional>
#include <string>
#include <vector>

namespace ccm::detail {

// The import's result: the scene, and the influence lists its weights were built from.
struct ImportedScene {
  Scene scene;
  std::vector<std::vector<Influence>> influences;
};

// Runs `import` with a fresh warning log and encodes its scene and warnings, or the exception
// it threw: InputError and its kinds, LogicError, std::bad_alloc (as an InputError saying the
// importer ran out of memory, `memory_note` appended) and any other std::exception (as an
// InputError naming `source`). Never throws but for memory while encoding.
std::string encode_import_outcome(const std::function<ImportedScene(WarningLog*)>& import,
                                  const std::string& source, const std::string& memory_note);

// The scene back, its warnings added to `warnings` (when given) as the import would have
// added them; or the encoded error, thrown again as its own type. Throws InputError naming
// `source` when the bytes are cut short or malformed.
Scene decode_import_outcome(const std::string& bytes, const std::string& source,
                            WarningLog* warnings);

}  // namespace ccm::detail
