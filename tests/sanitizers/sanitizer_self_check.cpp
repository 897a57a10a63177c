// The sanitizer build's own check: each argument commits one kind of bug the build must catch
// (heap overflow, use after free, leak, signed overflow, misaligned load, out-of-bounds index, NaN
// cast to int), so the tests around it prove the flags and the run-time options really reach the
// programs ctest starts. "clean" commits none and must exit 0.
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

namespace {

// Values the optimiser cannot see through, so every bug survives -O1.
volatile int g_index = 8;
volatile int g_count = 8;  // a size UBSan's object-size check cannot know: ASan's case
volatile int g_big = INT_MAX;

int heap_overflow() {
  int* values = new int[g_count]();
  const int value = values[g_index];  // one past the end
  delete[] values;
  return value;
}

int use_after_free() {
  int* values = new int[8]();
  delete[] values;
  return values[g_index - 8];
}

int leak() {
  int* values = new int[8]();
  values[0] = g_index;
  std::printf("%p\n", static_cast<void*>(values));
  values = nullptr;  // the only pointer is gone: a definite leak at exit
  return 0;
}

int signed_overflow() {
  return g_big + g_index;
}

int misaligned_load() {
  alignas(8) char bytes[16] = {};
  const int* misaligned = reinterpret_cast<const int*>(bytes + 1 + (g_index - 8));
  return *misaligned;
}

// A NaN resolution or angle turned into a count: UB, caught by -fsanitize=float-cast-overflow.
volatile double g_nan = __builtin_nan("");
int nan_to_int() {
  return static_cast<int>(g_nan);
}

int out_of_bounds_index() {
  int values[8] = {};
  return values[g_index];
}

}  // namespace

int main(int argc, char** argv) {
  const std::string_view kind = argc > 1 ? argv[1] : "";
  if (kind == "clean") return 0;
  if (kind == "heap-buffer-overflow") return heap_overflow() == 12345 ? 3 : 0;
  if (kind == "heap-use-after-free") return use_after_free() == 12345 ? 3 : 0;
  if (kind == "leak") return leak();
  if (kind == "signed-integer-overflow") return signed_overflow() == 12345 ? 3 : 0;
  if (kind == "misaligned") return misaligned_load() == 12345 ? 3 : 0;
  if (kind == "nan-to-int") return nan_to_int() == 12345 ? 3 : 0;
  if (kind == "out-of-bounds") return out_of_bounds_index() == 12345 ? 3 : 0;
  std::fprintf(stderr, "sanitizer_self_check: unknown kind '%.*s'\n", static_cast<int>(kind.size()),
               kind.data());
  return 2;
}
