/* SHA-256 (FIPS 180-4) of a file, for the provenance on a report page:
 * the hash `sha256sum` prints, so a reader can tell which model file it
 * was. */
#ifndef DM_CLI_SHA256_H
#define DM_CLI_SHA256_H

/* hex: 64 lowercase hex digits and a NUL. 0, or -1 if the file cannot be
 * read (hex then ""). */
int cli_sha256_file(const char *path, char hex[65]);

#endif
