/* Files the server reads: a regular file checked by its size (fstat) before any byte is read,
 * the rule for file names a client gives (a plain name in one of the server's folders), and a
 * served scenario's robot looked up in the server's robot folder (protocol/README.md, "Rooms"). */
#include "codec/codec.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int name_char(int c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
         c == '_' || c == '.';
}

int codec_plain_name_ok(const char *s) {
  size_t n = strlen(s);
  if (n < 1 || n >= CODEC_NAME_MAX || s[0] == '.') return 0;
  for (size_t i = 0; i < n; i++)
    if (!name_char((unsigned char)s[i])) return 0;
  return 1;
}

void codec_json_in_dir(char *out, size_t n, const char *dir, const char *name) {
  size_t len = strlen(name);
  snprintf(out, n, "%s/%s%s", dir, name, len > 5 && strcmp(name + len - 5, ".json") == 0 ? "" : ".json");
}

int codec_read_file_max(const char *path, const char *shown, size_t max, char **text, size_t *len,
                        char *err, size_t errlen) {
  struct stat st;
  /* O_NONBLOCK: opening a FIFO must not wait for a writer (it is refused by fstat next) */
  int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  char *buf = NULL, big[64];
  const char *why = NULL;   /* why it is not read: one message for every refusal */
  size_t n = 0, cap = 0;
  if (!shown) shown = path;
  if (fd < 0) return codec_errorf(err, errlen, "cannot read '%s': %s", shown, strerror(errno));
  if (fstat(fd, &st) != 0) why = strerror(errno);
  else if (!S_ISREG(st.st_mode)) why = "not a regular file";
  else if (st.st_size < 0 || (unsigned long long)st.st_size > max)
    why = (snprintf(big, sizeof big, "larger than %zu bytes", max), big);
  /* one byte more than fstat said: a file that grew since is refused, not cut */
  else if (!(buf = malloc((cap = (size_t)st.st_size + 1) + 1))) why = "out of memory";
  while (!why && n < cap) {
    ssize_t got = read(fd, buf + n, cap - n);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) why = strerror(errno);
    if (got <= 0) break;
    n += (size_t)got;
  }
  if (!why && (n > max || n == cap))
    why = (snprintf(big, sizeof big, "larger than %zu bytes", n == cap ? (size_t)st.st_size : max), big);
  close(fd);
  if (why) {
    free(buf);
    return codec_errorf(err, errlen, "cannot read '%s': %s", shown, why);
  }
  buf[n] = '\0';
  *text = buf;
  *len = n;
  return 0;
}

int codec_read_json_file_max(const char *path, const char *shown, size_t max, cJSON **root, char *err,
                             size_t errlen) {
  char *text = NULL;
  size_t len = 0;
  *root = NULL;
  if (codec_read_file_max(path, shown, max, &text, &len, err, errlen)) return -1;
  int rc = codec_parse(text, len, shown ? shown : path, root, err, errlen);
  free(text);
  return rc;
}

int codec_served_robot(cJSON *scenario, const char *robot_dir, char *err, size_t errlen) {
  cJSON *it = cJSON_GetObjectItemCaseSensitive(scenario, "robot"), *robot = NULL;
  char path[4200], msg[512];
  if (!cJSON_IsString(it)) return 0;         /* an object, or the reader's error */
  const char *f = it->valuestring;
  if (!codec_plain_name_ok(f) || !robot_dir)
    return codec_errorf(err, errlen, "%s", CODEC_SERVED_ROBOT_RULE);
  codec_json_in_dir(path, sizeof path, robot_dir, f);
  if (access(path, F_OK) != 0)
    return codec_errorf(err, errlen, "robot: no robot '%s' in the server's robot folder", f);
  if (codec_read_json_file_max(path, f, CODEC_SERVED_MAX, &robot, msg, sizeof msg))
    return codec_errorf(err, errlen, "robot: %s", msg);
  cJSON_ReplaceItemInObjectCaseSensitive(scenario, "robot", robot);
  return 0;
}
