#include "situated/model_trainer/queue.hpp"

#include <gtest/gtest.h>

namespace mt = situated::model_trainer;
using mt::RequestOutcome;

namespace {

TEST(TrainingQueue, RequestsWaitForTheirSamplesAndRunInOrder) {
  mt::TrainingQueue q({}, 10, {});
  EXPECT_EQ(q.request(1, 8), RequestOutcome::kQueued);
  EXPECT_EQ(q.request(2, 12), RequestOutcome::kWaiting);
  EXPECT_EQ(q.request(3, 11), RequestOutcome::kWaiting);
  EXPECT_EQ(q.waiting(), 2u);
  EXPECT_TRUE(q.samples_now(11));
  ASSERT_EQ(q.queued(), 2u);
  EXPECT_EQ(q.next()->request_id, 1u);
  EXPECT_EQ(q.next()->request_id, 3u);
  EXPECT_FALSE(q.next().has_value());
  q.samples_now(12);
  const auto job = q.next();
  ASSERT_TRUE(job.has_value());
  EXPECT_EQ(job->request_id, 2u);
  EXPECT_EQ(job->samples, 12u);
}

TEST(TrainingQueue, TrainAtSizesOnceAndNotThoseAlreadyPassed) {
  mt::TrainingQueue q({5, 20, 30}, 20, {});  // restarted with 20 samples: 5 and 20 are done
  EXPECT_FALSE(q.samples_now(21));
  EXPECT_EQ(q.queued(), 0u);
  q.samples_now(30);
  q.samples_now(30);
  ASSERT_EQ(q.queued(), 1u);
  const auto job = q.next();
  EXPECT_EQ(job->samples, 30u);
  EXPECT_EQ(job->request_id, 0u);
}

TEST(TrainingQueue, ARequestIsAnsweredOnceEvenAcrossARestart) {
  mt::TrainingQueue q({}, 50, {});
  EXPECT_EQ(q.request(4, 40), RequestOutcome::kQueued);
  EXPECT_EQ(q.request(4, 40), RequestOutcome::kRepeat);  // delivered twice: queued once
  const auto job = q.next();
  EXPECT_EQ(q.request(4, 40), RequestOutcome::kQueued);  // before it finished: runs again
  q.next();
  q.finished(*job);
  EXPECT_EQ(q.last_request(), (mt::RequestKey{4, 40}));
  EXPECT_EQ(q.request(4, 40), RequestOutcome::kAnswered);
  // A train_at training afterwards leaves the answered request as it was.
  q.finished({60, 0});
  EXPECT_EQ(q.last_request(), (mt::RequestKey{4, 40}));

  // The restarted trainer starts from the checkpoint's last request.
  mt::TrainingQueue restarted({}, 50, q.last_request());
  EXPECT_EQ(restarted.request(4, 40), RequestOutcome::kAnswered);
  EXPECT_EQ(restarted.request(4, 45), RequestOutcome::kQueued);  // same id, other samples: another request
  EXPECT_EQ(restarted.request(5, 40), RequestOutcome::kQueued);
}

TEST(TrainingQueue, InvalidRequestsAreRefused) {
  mt::TrainingQueue q({}, 50, {});
  EXPECT_EQ(q.request(0, 10), RequestOutcome::kInvalid);
  EXPECT_EQ(q.request(1, 1), RequestOutcome::kInvalid);
  EXPECT_EQ(q.queued() + q.waiting(), 0u);
  EXPECT_STREQ(mt::to_string(RequestOutcome::kInvalid), "invalid: id must be > 0 and samples >= 2");
}

}  // namespace
