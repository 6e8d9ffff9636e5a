#include "io/base64.h"

static const char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

size_t sc_base64_encoded_size(size_t n)
{
    return (n + 2) / 3 * 4;
}

void sc_base64_encode(const unsigned char *in, size_t n, char *out)
{
    for (size_t i = 0; i < n; i += 3) {
        unsigned v = (unsigned)in[i] << 16;
        if (i + 1 < n)
            v |= (unsigned)in[i + 1] << 8;
        if (i + 2 < n)
            v |= in[i + 2];
        *out++ = alphabet[(v >> 18) & 63];
        *out++ = alphabet[(v >> 12) & 63];
        *out++ = i + 1 < n ? alphabet[(v >> 6) & 63] : '=';
        *out++ = i + 2 < n ? alphabet[v & 63] : '=';
    }
}

static int value_of(char c)
{
    if (c >= 'A' && c <= 'Z')
        return c - 'A';
    if (c >= 'a' && c <= 'z')
        return c - 'a' + 26;
    if (c >= '0' && c <= '9')
        return c - '0' + 52;
    if (c == '+')
        return 62;
    if (c == '/')
        return 63;
    return -1;
}

long sc_base64_decode(const char *in, size_t len, unsigned char *out, size_t *used)
{
    long n = 0;
    int quad[4], k = 0, pad = 0;
    size_t i = 0;
    for (; i < len; ++i) {
        char c = in[i];
        if (c == ' ' || c == '\n' || c == '\r' || c == '\t')
            continue;
        int v = c == '=' ? 0 : value_of(c);
        if (v < 0 || (pad && c != '='))
            return -1;
        pad += c == '=';
        if (c == '=' && k < 2) /* padding may only fill the last two places of a quadruple */
            return -1;
        quad[k++] = v;
        if (k < 4)
            continue;
        unsigned w =
            (unsigned)quad[0] << 18 | (unsigned)quad[1] << 12 | (unsigned)quad[2] << 6 | (unsigned)quad[3];
        out[n++] = (unsigned char)(w >> 16);
        if (pad < 2)
            out[n++] = (unsigned char)(w >> 8);
        if (pad < 1)
            out[n++] = (unsigned char)w;
        k = 0;
        if (pad) {
            ++i;
            break;
        }
    }
    if (k != 0)
        return -1;
    if (used)
        *used = i;
    return n;
}
