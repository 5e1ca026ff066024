// No heap allocation inside the loop after start-up: malloc and operator new
// are replaced by counting versions, armed by the first tick and disarmed
// after the loop (the loop's own counter via the ticks_done hook).
#include <dlfcn.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <new>

#include "loop_fixtures.hpp"

extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void __libc_free(void*);

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};
void count() {
  if (g_armed.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" void* malloc(size_t n) {
  count();
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t a, size_t b) {
  count();
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, size_t n) {
  count();
  return __libc_realloc(p, n);
}
extern "C" void free(void* p) { __libc_free(p); }
void* operator new(std::size_t n) {
  count();
  void* p = __libc_malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }

using namespace rrr;

TEST_CASE("the counter sees allocations (the test can fail)", "[alloc]") {
  g_allocations = 0;
  g_armed = true;
  void* p = std::malloc(16);
  auto* q = new int(3);
  g_armed = false;
  std::free(p);
  delete q;
  CHECK(g_allocations == 2);
}

TEMPLATE_TEST_CASE_SIG("no heap allocation per tick after start-up", "[alloc]", ((int M), M), 0, 1, 2) {
  LoopConfig c = test::default_config();
  c.integrator.method = static_cast<IntegratorMethod>(M);
  c.duration_s = 3.0;
  SpscRing<TickSample> ring(1 << 13);  // larger than the run: batch mode never waits
  ControlLoop loop(c, &ring);
  std::atomic<bool> stop{false};
  // Start-up is done: everything from here to the end of the ticks must not allocate.
  // (The fault text is built after the loop; with no fault it is empty, no allocation.)
  g_allocations = 0;
  g_armed = true;
  loop.run(stop);
  g_armed = false;
  INFO(integrator_method_name(c.integrator.method) << ": " << loop.result().ticks << " ticks");
  REQUIRE(loop.result().reason == StopReason::kCompleted);
  CHECK(g_allocations == 0);
}

TEST_CASE("no heap allocation per tick in real-time mode either", "[alloc]") {
  LoopConfig c = test::default_config();
  c.batch = false;
  c.duration_s = 0.3;
  SpscRing<TickSample> ring(1 << 10);
  ControlLoop loop(c, &ring);
  std::atomic<bool> stop{false};
  g_allocations = 0;
  g_armed = true;
  loop.run(stop);
  g_armed = false;
  REQUIRE(loop.result().reason == StopReason::kCompleted);
  CHECK(g_allocations == 0);
}
