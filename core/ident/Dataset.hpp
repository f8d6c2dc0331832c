// SPDX-License-Identifier: Apache-2.0
#pragma once
// Identification data from files: any CSV with a header row (the recorder's, or a user's),
// choosing the time, input and output columns; a time base that is not uniform is resampled
// (linear interpolation) with a warning; detrending; a train / validation split. Bad files
// fail naming the file, the line and the column.
#include <stdexcept>

#include "util/Error.hpp"
#include <string>
#include <vector>

#include "ident/Estimation.hpp"

namespace wb::ident {

/// Identification data that cannot be used (file, line and column in the message).
struct DataError : Error {
  using Error::Error;
};

struct LoadedData {
  IdData data;
  std::vector<double> t;  ///< s, uniform (after resampling)
  std::vector<std::string> warnings;
};

/// Columns by header name (or by 0-based index written as a number).
LoadedData loadCsv(const std::string& path, const std::string& time, const std::string& input, const std::string& output);

enum class Detrend { None, Mean, Linear };
/// Remove the mean (or the best line) of u and y; the means go to u0, y0 (zero for None).
IdData detrend(const IdData& d, Detrend how, double* u0 = nullptr, double* y0 = nullptr);
/// The first `fraction` of the samples and the rest.
std::pair<IdData, IdData> split(const IdData& d, double fraction);

}  // namespace wb::ident
