/* Base64 (RFC 4648, standard alphabet, '=' padding), as VTK XML files use it for inline binary
 * data arrays. */
#ifndef SC_IO_BASE64_H
#define SC_IO_BASE64_H

#include <stddef.h>

/* Characters needed for n bytes (without terminator). */
size_t sc_base64_encoded_size(size_t n);
/* Writes sc_base64_encoded_size(n) characters to out (no terminator). */
void sc_base64_encode(const unsigned char *in, size_t n, char *out);
/* Decodes `len` characters (whitespace is skipped; decoding stops after a padded quadruple, and
 * *used receives the characters consumed so that a concatenation of separately padded streams can
 * be read piece by piece). out must hold 3*(len/4)+3 bytes. Returns the byte count or -1 on a
 * character outside the alphabet or a truncated quadruple. */
long sc_base64_decode(const char *in, size_t len, unsigned char *out, size_t *used);

#endif
