// flexrom::rom build identity (keeps the library non-empty while reductions are added).
namespace flexrom::rom {
const char* library_name() { return "flexrom::rom"; }
}  // namespace flexrom::rom
