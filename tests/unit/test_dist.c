/* dm_dist without MPI: ranks as threads over an in-memory transport. For
 * 1..4 ranks, 1..2 threads each and 0..17 tasks of results of different
 * lengths, each rank runs exactly its share (k mod size) and rank 0 ends
 * with every task's result as a serial run gives it; dm_dist_agree gives
 * every rank the first failure and each rank's status; a result that does
 * not read back is refused naming the rank and the task; the launcher's
 * environment gives the job's size. */
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "dm_dist.h"
#include "dm_test.h"

#define MAX_RANKS 4
#define MAX_TASKS 17

/* The mailbox: per (from, to) a FIFO of messages. */
typedef struct msg {
  unsigned char *p;
  size_t n;
  struct msg *next;
} msg;

static struct {
  pthread_mutex_t lock;
  pthread_cond_t cond;
  msg *head[MAX_RANKS][MAX_RANKS], *tail[MAX_RANKS][MAX_RANKS];
} box = {PTHREAD_MUTEX_INITIALIZER, PTHREAD_COND_INITIALIZER, {{0}}, {{0}}};

typedef struct rank_ctx {
  int rank;
  dm_dist d;
  double *res[MAX_TASKS];
  size_t len[MAX_TASKS];
  int calls[MAX_TASKS];
  int corrupt; /* pack one byte too many for task 1 */
  size_t n_tasks;
  int threads, status, rc_run, rc_agree, rcs[MAX_RANKS];
  dm_error err;
} rank_ctx;

static int box_send(void *ctx, int to, const void *buf, size_t n,
                    dm_error *err) {
  (void)err;
  int from = ((rank_ctx *)ctx)->rank;
  msg *m = calloc(1, sizeof *m);
  m->p = malloc(n + 1);
  if (n)
    memcpy(m->p, buf, n);
  m->n = n;
  pthread_mutex_lock(&box.lock);
  if (box.tail[from][to])
    box.tail[from][to]->next = m;
  else
    box.head[from][to] = m;
  box.tail[from][to] = m;
  pthread_cond_broadcast(&box.cond);
  pthread_mutex_unlock(&box.lock);
  return 0;
}

static int box_recv(void *ctx, int from, unsigned char **buf, size_t *n,
                    dm_error *err) {
  (void)err;
  int to = ((rank_ctx *)ctx)->rank;
  pthread_mutex_lock(&box.lock);
  while (!box.head[from][to])
    pthread_cond_wait(&box.cond, &box.lock);
  msg *m = box.head[from][to];
  box.head[from][to] = m->next;
  if (!m->next)
    box.tail[from][to] = NULL;
  pthread_mutex_unlock(&box.lock);
  *buf = m->p;
  *n = m->n;
  free(m);
  return 0;
}

/* Task k: k % 5 + 1 values, each a function of k and its index. */
static double value(size_t k, size_t i) { return (double)k * 1.5 - i / 7.0; }

static void task(void *arg, size_t k) {
  rank_ctx *c = arg;
  c->calls[k]++;
  c->len[k] = k % 5 + 1;
  c->res[k] = malloc(c->len[k] * sizeof(double));
  for (size_t i = 0; i < c->len[k]; i++)
    c->res[k][i] = value(k, i);
}

static int pack(void *arg, size_t k, dm_dist_buf *b) {
  rank_ctx *c = arg;
  uint64_t n = c->len[k];
  dm_dist_put(b, &n, sizeof n);
  dm_dist_put(b, c->res[k], c->len[k] * sizeof(double));
  if (c->corrupt && k == 1)
    dm_dist_put(b, "x", 1);
  return 0;
}

static int unpack(void *arg, size_t k, dm_dist_reader *r) {
  rank_ctx *c = arg;
  uint64_t n;
  if (dm_dist_get(r, &n, sizeof n) || n > 5)
    return DM_EINTERNAL;
  c->len[k] = (size_t)n;
  c->res[k] = malloc((size_t)n * sizeof(double) + 1);
  return dm_dist_get(r, c->res[k], (size_t)n * sizeof(double)) ? DM_EINTERNAL
                                                               : 0;
}

static void *rank_main(void *arg) {
  rank_ctx *c = arg;
  c->rc_agree = dm_dist_agree(&c->d, c->status, c->rcs, &c->err);
  if (!c->rc_agree)
    c->rc_run = dm_dist_run(&c->d, c->n_tasks, c->threads, task, c, NULL, NULL,
                            pack, unpack, &c->err);
  return NULL;
}

static rank_ctx ranks[MAX_RANKS];

/* One job of `size` ranks; statuses per rank (NULL: all 0). */
static void job(int size, size_t n_tasks, int threads, const int *status,
                int corrupt_rank) {
  pthread_t th[MAX_RANKS];
  for (int r = 0; r < size; r++) {
    rank_ctx *c = &ranks[r];
    memset(c, 0, sizeof *c);
    c->rank = r;
    c->d = (dm_dist){
        .rank = r, .size = size, .ctx = c, .send = box_send, .recv = box_recv};
    c->n_tasks = n_tasks;
    c->threads = threads;
    c->status = status ? status[r] : 0;
    c->corrupt = r == corrupt_rank;
  }
  for (int r = 0; r < size; r++)
    pthread_create(&th[r], NULL, rank_main, &ranks[r]);
  for (int r = 0; r < size; r++)
    pthread_join(th[r], NULL);
}

/* The results, and the messages left unread (rank 0 stops reading at a
 * result that does not read back). */
static void job_free(int size) {
  for (int r = 0; r < size; r++)
    for (size_t k = 0; k < MAX_TASKS; k++)
      free(ranks[r].res[k]);
  for (int a = 0; a < MAX_RANKS; a++)
    for (int b = 0; b < MAX_RANKS; b++)
      while (box.head[a][b]) {
        msg *m = box.head[a][b];
        box.head[a][b] = m->next;
        free(m->p);
        free(m);
      }
  memset(box.tail, 0, sizeof box.tail);
}

int main(void) {
  static const size_t counts[] = {0, 1, 5, 17};
  for (int size = 1; size <= MAX_RANKS; size++)
    for (int threads = 1; threads <= 2; threads++)
      for (size_t ci = 0; ci < sizeof counts / sizeof counts[0]; ci++) {
        size_t n = counts[ci];
        job(size, n, threads, NULL, -1);
        int own = 1, all = 1;
        size_t shares = 0;
        for (int r = 0; r < size; r++) {
          CHECK(ranks[r].rc_run == 0 && ranks[r].rc_agree == 0,
                "%d ranks, %zu tasks: rank %d: %s", size, n, r,
                ranks[r].err.msg);
          shares += dm_dist_share(&ranks[r].d, n);
          for (size_t k = 0; k < n; k++)
            own &= ranks[r].calls[k] == ((int)(k % (size_t)size) == r);
        }
        for (size_t k = 0; k < n; k++) {
          all &= ranks[0].res[k] != NULL && ranks[0].len[k] == k % 5 + 1;
          for (size_t i = 0; all && i < ranks[0].len[k]; i++)
            all &= ranks[0].res[k][i] == value(k, i);
        }
        CHECK(shares == n, "%d ranks, %zu tasks: the shares sum to %zu", size,
              n, shares);
        CHECK(own,
              "%d ranks x %d threads, %zu tasks: a rank ran another's "
              "task, or one twice",
              size, threads, n);
        CHECK(all, "%d ranks x %d threads, %zu tasks: rank 0 lacks a result",
              size, threads, n);
        job_free(size);
      }

  /* the agreement: rank 2 fails, every rank stops with its code */
  int st[3] = {0, 0, 3};
  job(3, 5, 1, st, -1);
  for (int r = 0; r < 3; r++) {
    CHECK(ranks[r].rc_agree == 3, "rank %d: agreement %d, not 3", r,
          ranks[r].rc_agree);
    CHECK(ranks[r].rcs[0] == 0 && ranks[r].rcs[1] == 0 && ranks[r].rcs[2] == 3,
          "rank %d: the statuses", r);
    CHECK(ranks[r].calls[0] + ranks[r].calls[1] + ranks[r].calls[2] == 0,
          "rank %d ran a task after a failed agreement", r);
  }
  job_free(3);
  int st2[2] = {6, 2};
  job(2, 0, 1, st2, -1);
  CHECK(ranks[1].rc_agree == 6, "the first failure in rank order: %d",
        ranks[1].rc_agree);
  job_free(2);

  /* a result that does not read back */
  job(3, 5, 1, NULL, 1);
  CHECK(ranks[0].rc_run == DM_EINTERNAL &&
            strcmp(ranks[0].err.msg,
                   "rank 1: task 1: its result does not read back") == 0,
        "corrupt result: %d '%s'", ranks[0].rc_run, ranks[0].err.msg);
  job_free(3);

  /* the launcher's environment */
  unsetenv("OMPI_COMM_WORLD_SIZE");
  unsetenv("PMI_SIZE");
  CHECK(dm_dist_launched_size() == 1, "no launcher");
  setenv("PMI_SIZE", "5", 1);
  CHECK(dm_dist_launched_size() == 5, "PMI_SIZE 5");
  setenv("OMPI_COMM_WORLD_SIZE", "3", 1);
  CHECK(dm_dist_launched_size() == 3, "OMPI_COMM_WORLD_SIZE first");
  setenv("OMPI_COMM_WORLD_SIZE", "3x", 1);
  CHECK(dm_dist_launched_size() == 5, "a malformed size is skipped");
  return dm_test_end();
}
