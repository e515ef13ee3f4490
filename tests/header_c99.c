/* header_c99.c - the public header compiles as strict C99 (-std=c99 -Wall
 * -Wextra -pedantic -Werror, see tests/meson.build) with every _INIT macro,
 * and the runtime version matches the header's. */
#include <isocast/isocast.h>

#include <stdio.h>
#include <string.h>

int main(void)
{
    isocast_volume_desc vd = ISOCAST_VOLUME_DESC_INIT;
    isocast_raw_desc rd = ISOCAST_RAW_DESC_INIT;
    isocast_generator_desc gd = ISOCAST_GENERATOR_DESC_INIT;
    isocast_volume_info vi = ISOCAST_VOLUME_INFO_INIT;
    isocast_index_desc xd = ISOCAST_INDEX_DESC_INIT;
    isocast_index_info xi = ISOCAST_INDEX_INFO_INIT;
    isocast_frame_stats fs = ISOCAST_FRAME_STATS_INIT;
    isocast_thread_stats ts = ISOCAST_THREAD_STATS_INIT;
    isocast_load_desc ld = ISOCAST_LOAD_DESC_INIT;
    int bad = 0;
    bad |= vd.size != sizeof vd;
    bad |= rd.size != sizeof rd;
    bad |= gd.size != sizeof gd;
    bad |= vi.size != sizeof vi;
    bad |= xd.size != sizeof xd;
    bad |= xi.size != sizeof xi;
    bad |= fs.size != sizeof fs;
    bad |= ts.size != sizeof ts;
    bad |= ld.size != sizeof ld;
    bad |= !ISOCAST_HAS_FIELD(&vi, isocast_volume_info, nonfinite_count);
    bad |= ISOCAST_CHANNEL_BIT(ISOCAST_CHANNEL_DEPTH) != 4;
    if (isocast_version_number() != ISOCAST_VERSION_NUMBER) {
        fprintf(stderr, "runtime version %u, header %u\n", (unsigned)isocast_version_number(),
                (unsigned)ISOCAST_VERSION_NUMBER);
        bad = 1;
    }
    if (strcmp(isocast_version_string(), ISOCAST_VERSION_STRING) != 0) bad = 1;
    if (bad) fprintf(stderr, "header_c99: FAIL\n");
    return bad;
}
