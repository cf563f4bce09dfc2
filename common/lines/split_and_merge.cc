#include "common/lines/split_and_merge.h"

#include <algorithm>
#include <cmath>

#include "common/lines/line_fit.h"

namespace mrslam {

double MaxDistanceFromFit(const Eigen::Vector2d* points, IndexRange range) {
  const Eigen::Vector2d* p = points + range.begin;
  const size_t n = static_cast<size_t>(range.size());
  Eigen::Vector2d normal;
  double offset;
  FitNormalFromMoments(ComputeMoments(p, n), &normal, &offset);
  double max_distance = 0.0;
  for (size_t i = 0; i < n; ++i) {
    max_distance = std::max(max_distance, std::abs(normal.dot(p[i]) - offset));
  }
  return max_distance;
}

void SplitAndMerge::Split(const Eigen::Vector2d* points, IndexRange group, double split_distance) {
  stack_.clear();
  stack_.push_back(group);
  while (!stack_.empty()) {
    const IndexRange r = stack_.back();
    stack_.pop_back();
    const Eigen::Vector2d& a = points[r.begin];
    const Eigen::Vector2d& b = points[r.end - 1];
    const Eigen::Vector2d chord = b - a;
    const double chord_length = chord.norm();
    int farthest = -1;
    double max_distance = 0.0;
    for (int i = r.begin + 1; i < r.end - 1; ++i) {
      const Eigen::Vector2d d = points[i] - a;
      // Distance from the chord; from its start when the chord has no length.
      const double distance = chord_length > 1e-12
                                  ? std::abs(chord.x() * d.y() - chord.y() * d.x()) / chord_length
                                  : d.norm();
      if (distance > max_distance) {
        max_distance = distance;
        farthest = i;
      }
    }
    if (farthest < 0 || max_distance <= split_distance) {
      pieces_.push_back(r);
      continue;
    }
    // Right piece first so that the left one is handled (and output) first.
    stack_.push_back({farthest, r.end});
    stack_.push_back({r.begin, farthest + 1});
  }
}

void SplitAndMerge::Run(const Eigen::Vector2d* points, const std::vector<IndexRange>& groups,
                        const SplitMergeParams& params, std::vector<IndexRange>* segments) {
  segments->clear();
  for (const IndexRange& group : groups) {
    if (group.size() < 2) continue;
    pieces_.clear();
    Split(points, group, params.split_distance);
    // Merge step over this group's pieces, which are contiguous and share end points.
    IndexRange current = pieces_[0];
    for (size_t k = 1; k < pieces_.size(); ++k) {
      const IndexRange joined{current.begin, pieces_[k].end};
      if (MaxDistanceFromFit(points, joined) <= params.merge_distance) {
        current = joined;
      } else {
        segments->push_back(current);
        current = pieces_[k];
      }
    }
    segments->push_back(current);
  }
  // Neighbours from one group share their boundary point; it stays with the segment
  // whose line (fitted without it) passes closer, so that a beam that missed the exact
  // corner does not pull the other wall's fit.
  for (size_t k = 1; k < segments->size(); ++k) {
    IndexRange& left = (*segments)[k - 1];
    IndexRange& right = (*segments)[k];
    if (left.end - 1 != right.begin || left.size() < 3 || right.size() < 3) continue;
    const Eigen::Vector2d& shared = points[right.begin];
    Eigen::Vector2d normal;
    double offset;
    FitNormalFromMoments(ComputeMoments(points + left.begin, left.size() - 1), &normal, &offset);
    const double to_left = std::abs(normal.dot(shared) - offset);
    FitNormalFromMoments(ComputeMoments(points + right.begin + 1, right.size() - 1), &normal,
                         &offset);
    const double to_right = std::abs(normal.dot(shared) - offset);
    if (to_left <= to_right) {
      ++right.begin;
    } else {
      --left.end;
    }
  }
}

}  // namespace mrslam
