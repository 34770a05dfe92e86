#pragma once
// Typed topic, writer and reader over the Cyclone C API.
#include <dds/dds.h>

#include <algorithm>
#include <atomic>
#include <string>
#include <vector>

#include "dds/entity.h"
#include "dds/error.h"
#include "dds/participant.h"
#include "dds/qos.h"
#include "dds/topics.h"

namespace comap::dds {

template <typename T>
Entity make_topic(const Participant& participant, const dds_qos_t* qos) {
  return Entity(check(dds_create_topic(participant.get(), TopicTraits<T>::descriptor(),
                                       TopicTraits<T>::name, qos, nullptr),
                      std::string("creating topic ") + TopicTraits<T>::name));
}

template <typename T>
class Writer {
 public:
  Writer(const Participant& participant, const Qos& qos)
      : topic_(make_topic<T>(participant, qos.get())),
        writer_(check(dds_create_writer(participant.get(), topic_.get(), qos.get(), nullptr),
                      std::string("creating writer on ") + TopicTraits<T>::name)) {}

  // Blocks up to the QoS's max blocking time when the history is full; a timeout throws.
  void write(const T& sample) const {
    check(dds_write(writer_.get(), &sample), std::string("writing ") + TopicTraits<T>::name);
  }
  // As write, but a timeout (a reader that does not keep up with a keep-all writer, or a full
  // reader in this process) returns false instead of throwing; other errors still throw.
  bool try_write(const T& sample) const {
    const dds_return_t rc = dds_write(writer_.get(), &sample);
    if (rc == DDS_RETCODE_TIMEOUT) return false;
    check(rc, std::string("writing ") + TopicTraits<T>::name);
    return true;
  }
  // Sends what Cyclone may still hold packed for a later datagram (before a process exits).
  void flush() const { dds_write_flush(writer_.get()); }  // returns nothing to check
  void unregister(const T& key_sample) const {
    check(dds_unregister_instance(writer_.get(), &key_sample),
          std::string("unregistering an instance of ") + TopicTraits<T>::name);
  }
  // Waits until every matched reader has acknowledged what was written; false on timeout.
  bool wait_for_acks(double timeout_seconds) const {
    const dds_return_t rc =
        dds_wait_for_acks(writer_.get(), static_cast<dds_duration_t>(timeout_seconds * 1e9));
    if (rc == DDS_RETCODE_TIMEOUT) return false;
    check(rc, std::string("waiting for acknowledgements on ") + TopicTraits<T>::name);
    return true;
  }
  // Number of readers currently matched.
  std::uint32_t matched_readers() const {
    dds_publication_matched_status_t status{};
    check(dds_get_publication_matched_status(writer_.get(), &status),
          std::string("reading match status of ") + TopicTraits<T>::name);
    return status.current_count;
  }
  dds_entity_t get() const { return writer_.get(); }

 private:
  Entity topic_;
  Entity writer_;
};

template <typename T>
class Reader {
 public:
  Reader(const Participant& participant, const Qos& qos)
      : topic_(make_topic<T>(participant, qos.get())),
        reader_(check(dds_create_reader(participant.get(), topic_.get(), qos.get(), nullptr),
                      std::string("creating reader on ") + TopicTraits<T>::name)) {}

  // Takes up to max_samples with loaned buffers and calls fn(sample, info) for each valid
  // one; returns how many valid samples were taken. One thread at a time per Reader.
  template <typename Fn>
  int take_each(Fn&& fn, std::size_t max_samples = 64) const {
    std::vector<void*> buffers(pointer_slots(max_samples), nullptr);
    std::vector<dds_sample_info_t> infos(max_samples);
    const dds_return_t n = check(dds_take(reader_.get(), buffers.data(), infos.data(), max_samples,
                                          static_cast<uint32_t>(max_samples)),
                                 std::string("taking from ") + TopicTraits<T>::name);
    int valid = 0;
    try {
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        ++valid;
        fn(*static_cast<const T*>(buffers[i]), infos[i]);
      }
    } catch (...) {
      dds_return_loan(reader_.get(), buffers.data(), n);
      throw;
    }
    check(dds_return_loan(reader_.get(), buffers.data(), n),
          std::string("returning loan to ") + TopicTraits<T>::name);
    return valid;
  }
  // How long the pointer array of a take of max_samples must be. Cyclone (0.10's
  // dds_read_impl) keeps the loan of a reader's largest take and, when a later take of fewer
  // samples reuses it, sets one pointer per sample of that whole loan, not max_samples: a
  // take of 64 after one of 256 wrote 192 pointers past a 64-entry array (a heap overflow,
  // seen later as "double free or corruption"). So the array is as long as the largest take
  // this reader has made; only max_samples are taken.
  std::size_t pointer_slots(std::size_t max_samples) const {
    std::size_t largest = largest_take_.load();
    while (largest < max_samples && !largest_take_.compare_exchange_weak(largest, max_samples)) {
    }
    return std::max(largest, max_samples);
  }
  std::uint32_t matched_writers() const {
    dds_subscription_matched_status_t status{};
    check(dds_get_subscription_matched_status(reader_.get(), &status),
          std::string("reading match status of ") + TopicTraits<T>::name);
    return status.current_count;
  }
  dds_entity_t get() const { return reader_.get(); }

 private:
  Entity topic_;
  Entity reader_;
  mutable std::atomic<std::size_t> largest_take_{0};
};

}  // namespace comap::dds
