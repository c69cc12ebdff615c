/* Tests of server/net/wire.c: the upgrade check accepts a browser's request and refuses h2c,
 * other versions, bad keys and missing pieces with 400; the router sends GET and HEAD of
 * /healthz and /metrics to their handlers and paths with control bytes to 400; close payloads are judged as
 * RFC 6455 7.4 says; reassembly survives empty fragments, refuses oversize and non-UTF-8
 * messages with 1009 and 1007, and holds no memory afterwards. */
#include "testutil.h"

#include <string.h>

#include "net/wire.h"

static NetWireUpgrade browser(void) {
  NetWireUpgrade u = {"websocket", "keep-alive, Upgrade", "13", "dGhlIHNhbXBsZSBub25jZQ==",
                      "chat, mmsim.v1", "127.0.0.1:8080"};
  return u;
}

static void test_upgrade_check(void **state) {
  (void)state;
  const char *why = "";
  NetWireUpgrade u = browser();
  assert_int_equal(net_wire_upgrade_check(&u, &why), 0);
  u.upgrade = "WebSocket";
  assert_int_equal(net_wire_upgrade_check(&u, &why), 0);
  struct { NetWireUpgrade u; const char *says; } bad[] = {
    {browser(), "h2c"}, {browser(), "Connection"}, {browser(), "Version"}, {browser(), "Version"},
    {browser(), "Version"}, {browser(), "Key"}, {browser(), "Key"}, {browser(), "Key"},
    {browser(), "mmsim.v1"}, {browser(), "mmsim.v1"}, {browser(), "Host"},
  };
  bad[0].u.upgrade = "h2c";
  bad[1].u.connection = "keep-alive";
  bad[2].u.version = "8";
  bad[3].u.version = "99";
  bad[4].u.version = NULL;
  bad[5].u.key = "abc";
  bad[6].u.key = NULL;
  bad[7].u.key = "dGhlIHNhbXBsZSBub25jZQ=!";
  bad[8].u.protocols = "chat";
  bad[9].u.protocols = NULL;
  bad[10].u.host = "";
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    why = "";
    if (net_wire_upgrade_check(&bad[i].u, &why) != 400 || !strstr(why, bad[i].says))
      fail_msg("case %zu: accepted or wrong reason '%s' (want '%s')", i, why, bad[i].says);
  }
}

static void test_route(void **state) {
  (void)state;
  assert_int_equal(net_wire_route("GET", "/healthz", 8), NET_ROUTE_HEALTHZ);
  assert_int_equal(net_wire_route("HEAD", "/healthz", 8), NET_ROUTE_HEALTHZ);
  assert_int_equal(net_wire_route("HEAD", "/metrics", 8), NET_ROUTE_METRICS);
  assert_int_equal(net_wire_route("POST", "/metrics", 8), NET_ROUTE_BAD_METHOD);
  assert_int_equal(net_wire_route("GET", "/healthz/", 9), NET_ROUTE_FILES);
  assert_int_equal(net_wire_route("GET", "/", 1), NET_ROUTE_FILES);
  assert_int_equal(net_wire_route("GET", "/\0x", 3), NET_ROUTE_BAD_PATH);
  assert_int_equal(net_wire_route("GET", "/healthz\0", 9), NET_ROUTE_BAD_PATH);
  assert_int_equal(net_wire_route("GET", "/\x01", 2), NET_ROUTE_BAD_PATH);
  assert_int_equal(net_wire_route("GET", "/a\nb", 4), NET_ROUTE_BAD_PATH);
  assert_int_equal(net_wire_route("GET", "/a\x1f", 3), NET_ROUTE_BAD_PATH);
  assert_int_equal(net_wire_route("GET", "/\x7f", 2), NET_ROUTE_BAD_PATH);
  assert_int_equal(net_wire_route("GET", "/a b~\xc3\xa9", 7), NET_ROUTE_FILES);
  assert_int_equal(net_wire_route("GET", "", 0), NET_ROUTE_BAD_PATH);
}

static void test_close_check(void **state) {
  (void)state;
  const char *why = "";
  static const struct { const char *p; size_t len; int want; } cases[] = {
    {"", 0, 0}, {"\x03\xe8", 2, 0}, {"\x03\xe8" "bye \xc3\xa9", 8, 0}, {"\x03\xf3", 2, 0},
    {"\x0b\xb8", 2, 0}, {"\x13\x87", 2, 0},                      /* 1000, 1011, 3000, 4999 */
    {"\x03", 1, 1002}, {"\x13\x88", 2, 1002}, {"\xff\xff", 2, 1002}, {"\x03\xe7", 2, 1002},
    {"\x03\xed", 2, 1002}, {"\x03\xee", 2, 1002}, {"\x03\xf7", 2, 1002}, {"\x07\xd0", 2, 1002},
    {"\x03\xe8\xff", 3, 1002}, {"\x03\xe8\xed\xa0\x80", 5, 1002},   /* a bad reason */
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
    if (net_wire_close_check((const unsigned char *)cases[i].p, cases[i].len, &why) != cases[i].want)
      fail_msg("close payload case %zu: not %d", i, cases[i].want);
}

static void test_inbox(void **state) {
  (void)state;
  NetInbox b = {NULL, 0, 0};
  /* one piece: handed over as it is, nothing held */
  NetTaken t = net_inbox_take(&b, "{}", 2, 1, 0, 100);
  assert_int_equal(t.what, NET_TAKE_MESSAGE);
  assert_int_equal(t.len, 2);
  assert_null(b.buf);
  /* an empty first fragment, then the message in two pieces */
  assert_int_equal(net_inbox_take(&b, NULL, 0, 0, 0, 100).what, NET_TAKE_MORE);
  assert_int_equal(net_inbox_take(&b, "{\"a\":", 5, 0, 0, 100).what, NET_TAKE_MORE);
  t = net_inbox_take(&b, "1}", 2, 1, 0, 100);
  assert_int_equal(t.what, NET_TAKE_MESSAGE);
  assert_int_equal(t.len, 7);
  assert_memory_equal(t.msg, "{\"a\":1}", 7);
  net_inbox_clear(&b);
  assert_null(b.buf);
  /* only empty fragments: an empty message */
  assert_int_equal(net_inbox_take(&b, NULL, 0, 0, 0, 100).what, NET_TAKE_MORE);
  t = net_inbox_take(&b, NULL, 0, 1, 0, 100);
  assert_int_equal(t.what, NET_TAKE_MESSAGE);
  assert_int_equal(t.len, 0);
  assert_non_null(t.msg);
  net_inbox_clear(&b);
  /* too large, whole or in pieces */
  char big[101];
  memset(big, 'x', sizeof big);
  t = net_inbox_take(&b, big, 101, 1, 0, 100);
  assert_int_equal(t.what, NET_TAKE_CLOSE);
  assert_int_equal(t.code, 1009);
  assert_int_equal(t.size, 101);
  assert_int_equal(net_inbox_take(&b, big, 60, 0, 0, 100).what, NET_TAKE_MORE);
  t = net_inbox_take(&b, big, 60, 1, 0, 100);
  assert_int_equal(t.code, 1009);
  assert_int_equal(t.size, 120);
  assert_null(b.buf);
  /* text must be UTF-8, also across a split sequence; binary need not be */
  assert_int_equal(net_inbox_take(&b, "\xc3", 1, 0, 0, 100).what, NET_TAKE_MORE);
  assert_int_equal(net_inbox_take(&b, "\xa9", 1, 1, 0, 100).what, NET_TAKE_MESSAGE);
  net_inbox_clear(&b);
  t = net_inbox_take(&b, "\xff", 1, 1, 0, 100);
  assert_int_equal(t.what, NET_TAKE_CLOSE);
  assert_int_equal(t.code, 1007);
  assert_int_equal(net_inbox_take(&b, "\xff", 1, 0, 0, 100).what, NET_TAKE_MORE);
  t = net_inbox_take(&b, "x", 1, 1, 0, 100);
  assert_int_equal(t.code, 1007);
  assert_null(b.buf);
  t = net_inbox_take(&b, "\xff", 1, 1, 1, 100);
  assert_int_equal(t.what, NET_TAKE_MESSAGE);
  assert_int_equal(t.binary, 1);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_upgrade_check),
    cmocka_unit_test(test_route),
    cmocka_unit_test(test_close_check),
    cmocka_unit_test(test_inbox),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
