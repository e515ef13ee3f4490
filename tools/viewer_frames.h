/* viewer_frames.h - asynchronous frames for the viewer.  A frame renders on
 * the library's threads; its DONE callback copies the colour into a buffer
 * under a mutex and wakes the SDL main thread with an event, and the main
 * thread uploads it.  One frame is in flight at a time: a newer request
 * cancels it, and the next frame starts when its DONE event arrives. */
#ifndef ISOCAST_VIEWER_FRAMES_H
#define ISOCAST_VIEWER_FRAMES_H

#include <isocast/isocast.h>

#include <SDL.h>

typedef struct viewer_frame {
    uint64_t id;
    uint32_t width, height;
    int scale;                 /* 1: full resolution, else the preview factor */
    uint64_t generation;       /* the viewer's scene generation it showed */
    isocast_status status;
    double ms;                 /* time_total_ms, when status is OK */
} viewer_frame;

typedef struct viewer_frames {
    isocast_renderer *renderer;
    Uint32 done_event;         /* SDL event type pushed on DONE */
    SDL_mutex *lock;
    /* under lock: the last finished frame and its colour */
    viewer_frame finished;
    uint8_t *rgba;
    size_t rgba_size;
    int has_new;
    /* main thread only */
    int in_flight;
    viewer_frame current;      /* the frame in flight */
    int cancel_sent;
} viewer_frames;

int  viewer_frames_init(viewer_frames *f, isocast_renderer *r);
void viewer_frames_destroy(viewer_frames *f);    /* cancels and waits first */
/* Starts a frame of width x height; the renderer's other settings are as staged. */
isocast_status viewer_frames_start(viewer_frames *f, uint32_t width, uint32_t height, int scale,
                                   uint64_t generation);
/* Asks the frame in flight to stop (no-op when none or already asked). */
void viewer_frames_cancel(viewer_frames *f);
/* Whether the frame in flight has delivered its DONE (the event only wakes
 * the main thread; this is the truth, so a lost wake-up costs a loop turn). */
int viewer_frames_ready(viewer_frames *f);
/* On the DONE event: waits for the frame to let go of the renderer and
 * returns what finished; the frame is no longer in flight. */
viewer_frame viewer_frames_finish(viewer_frames *f);
/* Calls upload(rgba, frame, user) under the lock if a frame with pixels
 * arrived since the last call; returns whether it did. */
int viewer_frames_take(viewer_frames *f, void (*upload)(const uint8_t *rgba, const viewer_frame *frame, void *user),
                       void *user);

#endif
