/* scripts/soak's heap probe for ASan builds (LD_PRELOAD'ed after libasan by `scripts/soak
 * --asan`; never linked into the product).
 *
 * Why: under ASan the host's resident memory is the program's heap plus ASan's own
 * bookkeeping (shadow, redzones, the quarantine, the stack depot that keeps every distinct
 * allocation stack for the process lifetime, size-class regions never given back to the
 * OS). RSS alone cannot tell a leak from that bookkeeping; ASan's own counters can.
 *
 * Once a second a detached thread writes one line to $FACEOVER_SOAK_HEAP_PROBE (written to
 * "<path>.tmp" and renamed, so a reader never sees half a line):
 *   <live bytes the program has malloc'ed and not freed> <bytes ASan's allocator has mapped>
 *   <free bytes> <unmapped bytes>
 * (__sanitizer_get_current_allocated_bytes, _get_heap_size, _get_free_bytes,
 * _get_unmapped_bytes). Every $FACEOVER_SOAK_HEAP_STATS_S seconds (default 60; 0 never) it
 * calls __asan_print_accumulated_stats(), which prints ASan's "Stats:" lines, the stack
 * depot's "StackDepot: N ids; M allocated" among them, to the host's stderr.
 * Without $FACEOVER_SOAK_HEAP_PROBE, or in a process without ASan, it does nothing.
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <fcntl.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

typedef size_t (*counter_fn)(void);
typedef void (*print_fn)(void);

static char path[4096], tmp_path[4100];
static counter_fn allocated, heap, free_bytes, unmapped;
static print_fn print_stats;
static long stats_every_s = 60;

static void *probe(void *arg) {
  (void)arg;
  for (long s = 1;; ++s) {
    struct timespec one = {1, 0};
    nanosleep(&one, NULL);
    char line[128];
    int n = snprintf(line, sizeof line, "%zu %zu %zu %zu\n", allocated(), heap(), free_bytes(), unmapped());
    int fd = open(tmp_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ssize_t w = write(fd, line, (size_t)n);
      close(fd);
      if (w == n) rename(tmp_path, path);
    }
    if (print_stats && stats_every_s > 0 && s % stats_every_s == 0) print_stats();
  }
  return NULL;
}

__attribute__((constructor)) static void start_probe(void) {
  const char *p = getenv("FACEOVER_SOAK_HEAP_PROBE");
  if (!p || !*p || strlen(p) >= sizeof path) return;
  allocated = (counter_fn)dlsym(RTLD_DEFAULT, "__sanitizer_get_current_allocated_bytes");
  heap = (counter_fn)dlsym(RTLD_DEFAULT, "__sanitizer_get_heap_size");
  free_bytes = (counter_fn)dlsym(RTLD_DEFAULT, "__sanitizer_get_free_bytes");
  unmapped = (counter_fn)dlsym(RTLD_DEFAULT, "__sanitizer_get_unmapped_bytes");
  print_stats = (print_fn)dlsym(RTLD_DEFAULT, "__asan_print_accumulated_stats");
  if (!allocated || !heap || !free_bytes || !unmapped) return;
  const char *every = getenv("FACEOVER_SOAK_HEAP_STATS_S");
  if (every && *every) stats_every_s = strtol(every, NULL, 10);
  strcpy(path, p);
  snprintf(tmp_path, sizeof tmp_path, "%s.tmp", path);
  pthread_t thread;
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setdetachstate(&attr, PTHREAD_CREATE_DETACHED);
  pthread_create(&thread, &attr, probe, NULL);
  pthread_attr_destroy(&attr);
}
