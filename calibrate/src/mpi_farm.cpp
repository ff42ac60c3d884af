// Open MPI is confined to this file (a build with PB_WITH_MPI).
#include "pb/calibrate/mpi_farm.hpp"

#include <mpi.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "pb/core/error.hpp"

namespace pb::calibrate {
namespace {

constexpr int kRequest = 1, kReply = 2, kStop = 3;

void send_text(const std::string& s, int to, int tag) {
  MPI_Send(s.data(), static_cast<int>(s.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

std::string receive_text(int from, int tag, MPI_Status& st) {
  MPI_Probe(from, tag, MPI_COMM_WORLD, &st);
  int n = 0;
  MPI_Get_count(&st, MPI_CHAR, &n);
  std::string s(static_cast<std::size_t>(n), '\0');
  MPI_Recv(s.data(), n, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return s;
}

/// Rank 0's side: free workers, MPI calls serialised by one mutex (MPI_THREAD_SERIALIZED).
struct Farm {
  std::mutex m;
  std::condition_variable cv;
  std::vector<int> free;

  Measurement evaluate(const std::vector<double>& x, int index, const std::vector<unsigned long>& seeds) {
    int w = 0;
    {
      std::unique_lock lk(m);
      cv.wait(lk, [&] { return !free.empty(); });
      w = free.back();
      free.pop_back();
      send_text(nlohmann::json{{"index", index}, {"x", x}, {"seeds", seeds}}.dump(), w, kRequest);
    }
    std::string reply;
    for (;;) {
      {
        std::lock_guard lk(m);
        int flag = 0;
        MPI_Status st;
        MPI_Iprobe(w, kReply, MPI_COMM_WORLD, &flag, &st);
        if (flag) {
          reply = receive_text(w, kReply, st);
          break;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    {
      std::lock_guard lk(m);
      free.push_back(w);
    }
    cv.notify_one();
    const auto j = nlohmann::json::parse(reply);
    Measurement r;
    r.values = j.at("values").get<std::vector<std::vector<double>>>();
    r.failure = j.at("failure").get<std::string>();
    if (j.contains("error")) throw Error(j["error"].get<std::string>());
    return r;
  }
};

void serve(const Evaluator& local) {
  for (;;) {
    MPI_Status st;
    MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
    if (st.MPI_TAG == kStop) {
      MPI_Recv(nullptr, 0, MPI_CHAR, 0, kStop, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      return;
    }
    const auto req = nlohmann::json::parse(receive_text(0, kRequest, st));
    nlohmann::json reply;
    try {
      const Measurement m = local(req.at("x").get<std::vector<double>>(), req.at("index").get<int>(),
                                  req.at("seeds").get<std::vector<unsigned long>>());
      reply = {{"values", m.values}, {"failure", m.failure}};
    } catch (const std::exception& e) {
      reply = {{"values", nlohmann::json::array()}, {"failure", ""}, {"error", e.what()}};
    }
    send_text(reply.dump(), 0, kReply);
  }
}

}  // namespace

bool mpi_built() { return true; }

int run_with_mpi(int& argc, char**& argv, const Evaluator& local,
                 const std::function<int(const Evaluator&, int)>& drive) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int rc = 0;
  if (size == 1) {
    rc = drive(local, 1);
  } else if (rank == 0) {
    auto farm = std::make_shared<Farm>();
    for (int w = size - 1; w >= 1; --w) farm->free.push_back(w);
    try {
      rc = drive([farm](const std::vector<double>& x, int i, const std::vector<unsigned long>& s) { return farm->evaluate(x, i, s); },
                 size - 1);
    } catch (...) {
      for (int w = 1; w < size; ++w) MPI_Send(nullptr, 0, MPI_CHAR, w, kStop, MPI_COMM_WORLD);
      MPI_Finalize();
      throw;
    }
    for (int w = 1; w < size; ++w) MPI_Send(nullptr, 0, MPI_CHAR, w, kStop, MPI_COMM_WORLD);
  } else {
    serve(local);
  }
  MPI_Finalize();
  return rc;
}

}  // namespace pb::calibrate
