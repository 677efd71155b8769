/* SPDX-License-Identifier: Apache-2.0 */
/* SocketCAN CAN_RAW transport. A plain non-blocking socket in the can-utils style. */
#define _DEFAULT_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include "transport.h"

int lcp_sc_open(const char *iface, const uint32_t *ids, unsigned n_ids, char *msg, size_t msg_len)
{
    if (n_ids == 0u || n_ids > LCP_SC_MAX_FILTERS) {
        snprintf(msg, msg_len, "%u receive filters requested, 1..%u supported", n_ids, LCP_SC_MAX_FILTERS);
        return -1;
    }
    int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd < 0) {
        snprintf(msg, msg_len, "socket(PF_CAN): %s%s", strerror(errno),
                 errno == EAFNOSUPPORT ? " (this kernel has no CAN; run inside `tools/lcp vm`)" : "");
        return -1;
    }
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    if (strlen(iface) >= sizeof ifr.ifr_name) {
        snprintf(msg, msg_len, "interface name '%s' too long", iface);
        close(fd);
        return -1;
    }
    strcpy(ifr.ifr_name, iface);
    if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
        snprintf(msg, msg_len, "no such CAN interface '%s' (try `tools/lcp bus up %s`)", iface, iface);
        close(fd);
        return -1;
    }
    int ifindex = ifr.ifr_ifindex;
    if (ioctl(fd, SIOCGIFFLAGS, &ifr) == 0 && !(ifr.ifr_flags & IFF_UP)) {
        snprintf(msg, msg_len, "interface '%s' is down (ip link set up %s)", iface, iface);
        close(fd);
        return -1;
    }
    /* Inputs only, one exact filter per id (standard data frames: EFF and RTR bits in
     * the mask must be 0 in the frame). */
    struct can_filter flt[LCP_SC_MAX_FILTERS];
    for (unsigned i = 0; i < n_ids; ++i) {
        flt[i].can_id = ids[i];
        flt[i].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    can_err_mask_t err_mask = CAN_ERR_MASK;
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, flt, (socklen_t)(n_ids * sizeof flt[0])) < 0 ||
        setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) < 0) {
        snprintf(msg, msg_len, "setsockopt(CAN_RAW_FILTER): %s", strerror(errno));
        close(fd);
        return -1;
    }
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifindex;
    if (bind(fd, (struct sockaddr *)&addr, sizeof addr) < 0) {
        snprintf(msg, msg_len, "bind(%s): %s", iface, strerror(errno));
        close(fd);
        return -1;
    }
    int fl = fcntl(fd, F_GETFL, 0);
    if (fl < 0 || fcntl(fd, F_SETFL, fl | O_NONBLOCK) < 0) {
        snprintf(msg, msg_len, "fcntl(O_NONBLOCK): %s", strerror(errno));
        close(fd);
        return -1;
    }
    return fd;
}

int lcp_sc_recv(int fd, lcp_frame_t *f)
{
    struct can_frame cf;
    /* One struct can_frame per read (CAN_RAW delivers whole frames, 16 bytes). */
    ssize_t n = read(fd, &cf, sizeof cf);
    if (n < 0) {
        return (errno == EAGAIN || errno == EWOULDBLOCK) ? 0 : -1;
    }
    if ((size_t)n != sizeof cf) {
        errno = EMSGSIZE;
        return -1;
    }
    memset(f, 0, sizeof *f);
    f->flags = (uint8_t)(((cf.can_id & CAN_EFF_FLAG) ? LCP_FRAME_EFF : 0u) |
                         ((cf.can_id & CAN_RTR_FLAG) ? LCP_FRAME_RTR : 0u) |
                         ((cf.can_id & CAN_ERR_FLAG) ? LCP_FRAME_ERR : 0u));
    f->id = cf.can_id & ((cf.can_id & CAN_EFF_FLAG) ? CAN_EFF_MASK : CAN_SFF_MASK);
    f->dlc = cf.len > 8u ? 8u : cf.len;
    memcpy(f->data, cf.data, f->dlc);
    return 1;
}

int lcp_sc_send(int fd, const lcp_frame_t *f)
{
    struct can_frame cf;
    memset(&cf, 0, sizeof cf);
    cf.can_id = f->id & CAN_SFF_MASK;
    cf.len = f->dlc > 8u ? 8u : f->dlc;
    memcpy(cf.data, f->data, cf.len);
    ssize_t n = write(fd, &cf, sizeof cf);
    if (n == (ssize_t)sizeof cf) {
        return 0;
    }
    if (n < 0 && (errno == ENOBUFS || errno == EAGAIN || errno == EWOULDBLOCK)) {
        return 1; /* full transmit queue: drop, never block the tick */
    }
    return -1;
}
