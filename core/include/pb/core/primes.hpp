#pragma once
/// Primes for other codes' seeds (LIGGGHTS takes prime seeds above 10,000).
namespace pb {

/// The smallest prime above n.
inline long next_prime(long n) {
  auto prime = [](long k) {
    if (k < 2) return false;
    for (long d = 2; d * d <= k; ++d)
      if (k % d == 0) return false;
    return true;
  };
  long k = n + 1;
  while (!prime(k)) ++k;
  return k;
}

}  // namespace pb
