// Placeholder until the server module lands (see the issue that builds it).
namespace doornav::server {
const char* ModuleName() { return "server"; }
}  // namespace doornav::server
