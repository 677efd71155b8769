/* SPDX-License-Identifier: Apache-2.0 */
/* LD_PRELOAD shim for fault-injection tests: the system call named in $LCP_FAIL_CALL
 * fails with EMFILE (or the errno in $LCP_FAIL_ERRNO); every other call goes through.
 * Used by test/vcan/test_ecu_vcan.py to check that lcp-ecu names each failing call. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/epoll.h>
#include <sys/signalfd.h>
#include <sys/socket.h>
#include <sys/timerfd.h>

static int should_fail(const char *name)
{
    const char *f = getenv("LCP_FAIL_CALL");
    if (f == NULL || strcmp(f, name) != 0) {
        return 0;
    }
    const char *e = getenv("LCP_FAIL_ERRNO");
    errno = e != NULL ? atoi(e) : EMFILE;
    return 1;
}

#define NEXT(name) ((__typeof__(&name))dlsym(RTLD_NEXT, #name))

int epoll_create1(int flags)
{
    return should_fail("epoll_create1") ? -1 : NEXT(epoll_create1)(flags);
}

int epoll_ctl(int ep, int op, int fd, struct epoll_event *ev)
{
    return should_fail("epoll_ctl") ? -1 : NEXT(epoll_ctl)(ep, op, fd, ev);
}

int timerfd_create(int clockid, int flags)
{
    return should_fail("timerfd_create") ? -1 : NEXT(timerfd_create)(clockid, flags);
}

int timerfd_settime(int fd, int flags, const struct itimerspec *n, struct itimerspec *o)
{
    return should_fail("timerfd_settime") ? -1 : NEXT(timerfd_settime)(fd, flags, n, o);
}

int signalfd(int fd, const sigset_t *mask, int flags)
{
    return should_fail("signalfd") ? -1 : NEXT(signalfd)(fd, mask, flags);
}

int setsockopt(int fd, int level, int name, const void *val, socklen_t len)
{
    return should_fail("setsockopt") ? -1 : NEXT(setsockopt)(fd, level, name, val, len);
}

int bind(int fd, const struct sockaddr *addr, socklen_t len)
{
    return should_fail("bind") ? -1 : NEXT(bind)(fd, addr, len);
}
