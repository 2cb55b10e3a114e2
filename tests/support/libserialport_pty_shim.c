/* Test-only LD_PRELOAD shim: lets Debian's libserialport 0.1.1 open pseudo-terminals, so the tests
 * can drive its code path with the emulator. It fakes two things for ptys only:
 *   - the sysfs lookup: lstat (imported as __lxstat) and readlink of /sys/class/tty/pts/N, which
 *     does not exist, answer as for a native (non-USB) tty;
 *   - the modem-control ioctls (TIOCMGET/TIOCMSET/TIOCMBIS/TIOCMBIC), which ptys refuse with
 *     ENOTTY, succeed (TIOCMGET reports DSR, CTS and DCD up).
 * Everything else goes to the real functions. Never linked into imutrack itself. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <stdarg.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

static const char kPtsSysfs[] = "/sys/class/tty/pts/";

static int is_pts_sysfs(const char* path) {
  return path && strncmp(path, kPtsSysfs, sizeof kPtsSysfs - 1) == 0;
}

int __lxstat(int version, const char* path, struct stat* buf) {
  (void)version;
  if (is_pts_sysfs(path)) {
    memset(buf, 0, sizeof *buf);
    buf->st_mode = S_IFLNK | 0777;
    return 0;
  }
  return lstat(path, buf);
}

ssize_t readlink(const char* path, char* buf, size_t size) {
  static ssize_t (*real)(const char*, char*, size_t);
  if (!real) real = (ssize_t(*)(const char*, char*, size_t))dlsym(RTLD_NEXT, "readlink");
  if (is_pts_sysfs(path)) {
    static const char target[] = "../../devices/virtual/tty/pts";
    const size_t n = sizeof target - 1 < size ? sizeof target - 1 : size;
    memcpy(buf, target, n);
    return (ssize_t)n;
  }
  return real(path, buf, size);
}

int ioctl(int fd, unsigned long request, ...) {
  static int (*real)(int, unsigned long, void*);
  if (!real) real = (int (*)(int, unsigned long, void*))dlsym(RTLD_NEXT, "ioctl");
  va_list ap;
  va_start(ap, request);
  void* arg = va_arg(ap, void*);
  va_end(ap);
  const int r = real(fd, request, arg);
  const int modem = request == TIOCMGET || request == TIOCMSET || request == TIOCMBIS ||
                    request == TIOCMBIC;
  if (r == -1 && modem && (errno == ENOTTY || errno == EINVAL)) {
    if (request == TIOCMGET) *(int*)arg = TIOCM_DSR | TIOCM_CTS | TIOCM_CAR;
    errno = 0;
    return 0;
  }
  return r;
}
