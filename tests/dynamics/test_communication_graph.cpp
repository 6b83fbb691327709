#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "mast/dynamics/graphs/communication_graph.hpp"
#include "tests/support/property_cases.hpp"
#include "tests/support/error_of.hpp"

namespace md = mast::dynamics;

namespace {

using mast::testing::error_of;

void expect_contains(const std::string& msg, const std::vector<std::string>& parts) {
  for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
}

using Nb = std::vector<std::vector<int>>;

}  // namespace

TEST(CommunicationGraph, OneDimensionalPerAxisRadiusIsInclusive) {
  // Agents at 0, 1, 2.5, 10 with r = 1.5: 0-1 (1.0), 1-2 (1.5, on the boundary), 3 isolated.
  const auto g = md::communication_graph(std::vector<double>{0.0, 1.0, 2.5, 10.0}, 1.5);
  EXPECT_EQ(g.neighbours, (Nb{{1}, {0, 2}, {1}, {}}));
  EXPECT_TRUE(g.adjacent(1, 2));
  EXPECT_FALSE(g.adjacent(0, 2));
}

TEST(CommunicationGraph, TwoDimensionalEuclidean) {
  // (0,0)-(3,4) at distance 5 <= 5; (0,0)-(4,4) at 5.66 > 5 although each axis is within 5.
  const std::vector<Eigen::Vector2d> p{{0, 0}, {3, 4}, {4, 4}, {-4, 0}};
  const auto g = md::communication_graph(p, 5.0);
  EXPECT_EQ(g.neighbours, (Nb{{1, 3}, {0, 2}, {1}, {0}}));
}

TEST(CommunicationGraph, RejectsBadRadiusAndPositions) {
  const std::vector<double> x{0.0, 1.0};
  for (double r : {0.0, -1.0, std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::quiet_NaN()})
    expect_contains(error_of([&] { md::communication_graph(x, r); }), {"radius", "r ="});
  expect_contains(error_of([] {
                    md::communication_graph(
                        std::vector<double>{0.0, 1.0, std::numeric_limits<double>::infinity()}, 1.0);
                  }),
                  {"agent 2", "inf"});
  const std::vector<Eigen::Vector2d> p{{0, 0}, {1, std::numeric_limits<double>::quiet_NaN()}};
  expect_contains(error_of([&] { md::communication_graph(p, 1.0); }), {"agent 1", "nan"});
}

TEST(SpanningTree, PathGraph) {
  const auto g = md::graph_from_edges(4, {{0, 1}, {1, 2}, {2, 3}});
  const auto t = md::distributed_spanning_tree(g, 0);
  EXPECT_EQ(t.parent, (std::vector<int>{-1, 0, 1, 2}));
  EXPECT_EQ(t.hop, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(t.rounds, 4);  // depth 3 + 1 quiescent round
  EXPECT_TRUE(t.unreached.empty());
  // Leader in the middle.
  const auto m = md::distributed_spanning_tree(g, 2);
  EXPECT_EQ(m.parent, (std::vector<int>{1, 2, -1, 2}));
  EXPECT_EQ(m.hop, (std::vector<int>{2, 1, 0, 1}));
  EXPECT_EQ(m.rounds, 3);
}

TEST(SpanningTree, TiesBrokenBySmallestId) {
  // Leader 0; agents 3 and 1 both at hop 1; agent 2 hears both with hop 1 and picks 1.
  // Agent 4 is adjacent to 2 (hop 2) and 3 (hop 1): the smaller hop wins, not the smaller id.
  // Agent 5 hears 2 and 4, both at hop 2: picks 2.
  const auto g = md::graph_from_edges(6, {{0, 3}, {0, 1}, {2, 3}, {2, 1}, {4, 2}, {4, 3},
                                          {5, 4}, {5, 2}});
  for (const auto& t : {md::distributed_spanning_tree(g, 0), md::breadth_first_tree(g, 0)}) {
    EXPECT_EQ(t.parent, (std::vector<int>{-1, 0, 1, 0, 3, 2}));
    EXPECT_EQ(t.hop, (std::vector<int>{0, 1, 2, 1, 2, 3}));
  }
  EXPECT_EQ(md::distributed_spanning_tree(g, 0).rounds, 4);
  EXPECT_EQ(md::breadth_first_tree(g, 0).rounds, 0);
}

TEST(SpanningTree, TieAmongThreeEqualParentsAndLeaderNotZero) {
  // Complete bipartite K_{2,3} plus leader 4 joined to 1, 2, 3: agent 0 and 5 hear 1, 2, 3.
  const auto g = md::graph_from_edges(6, {{4, 3}, {4, 2}, {4, 1}, {0, 3}, {0, 1}, {0, 2},
                                          {5, 2}, {5, 3}});
  const auto t = md::distributed_spanning_tree(g, 4);
  EXPECT_EQ(t.parent, (std::vector<int>{1, 4, 4, 4, -1, 2}));
  EXPECT_EQ(t.hop, (std::vector<int>{2, 1, 1, 1, 0, 2}));
  EXPECT_EQ(t.rounds, 3);
}

TEST(SpanningTree, DisconnectedAndIsolatedLeader) {
  const auto g = md::graph_from_edges(5, {{0, 1}, {2, 3}});
  const auto t = md::distributed_spanning_tree(g, 0);
  EXPECT_EQ(t.parent, (std::vector<int>{-1, 0, -1, -1, -1}));
  EXPECT_EQ(t.hop, (std::vector<int>{0, 1, -1, -1, -1}));
  EXPECT_EQ(t.unreached, (std::vector<int>{2, 3, 4}));
  EXPECT_EQ(t.rounds, 2);
  const auto iso = md::distributed_spanning_tree(g, 4);
  EXPECT_EQ(iso.rounds, 1);
  EXPECT_EQ(iso.unreached, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(md::tree_depth(iso), 0);
}

TEST(SpanningTree, RejectsBadLeaderAndMalformedGraph) {
  const auto g = md::graph_from_edges(3, {{0, 1}});
  expect_contains(error_of([&] { md::distributed_spanning_tree(g, 3); }), {"leader 3"});
  expect_contains(error_of([&] { md::breadth_first_tree(g, -1); }), {"leader -1"});
  md::CommunicationGraph one_way{{{1}, {}, {}}};
  expect_contains(error_of([&] { md::distributed_spanning_tree(one_way, 0); }),
                  {"agent 0", "neighbour 1", "undirected"});
  md::CommunicationGraph outside{{{7}, {}, {}}};
  expect_contains(error_of([&] { md::breadth_first_tree(outside, 0); }), {"agent 0", "7"});
  expect_contains(error_of([] { md::graph_from_edges(3, {{0, 3}}); }), {"(0, 3)"});
  expect_contains(error_of([] { md::graph_from_edges(3, {{1, 1}}); }), {"(1, 1)", "self-loop"});
}

// Property: the distributed tree equals the centralised BFS tree, validates, and uses
// depth + 1 rounds, on random geometric graphs (1-D per axis and 2-D), many disconnected.
TEST(SpanningTree, DistributedEqualsBreadthFirstOnRandomGeometricGraphs) {
  const int cases = mast::testing::property_cases("MAST_PROPERTY_CASES", 1000);
  std::mt19937_64 rng(20261213);
  std::uniform_int_distribution<int> size_dist(2, 60);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int connected = 0, disconnected = 0, deep = 0;
  for (int c = 0; c < cases; ++c) {
    const int n = size_dist(rng);
    const bool planar = c % 2 == 1;
    const double side = 10.0;
    // Radius from sparse (mostly disconnected) to dense (mostly connected).
    const double r = side * (planar ? 0.05 + 0.45 * unit(rng) : 0.02 + 0.3 * unit(rng));
    const int leader = std::uniform_int_distribution<int>(0, n - 1)(rng);
    std::vector<double> x;
    std::vector<Eigen::Vector2d> p;
    md::CommunicationGraph g;
    if (planar) {
      for (int i = 0; i < n; ++i) p.emplace_back(side * unit(rng), side * unit(rng));
      g = md::communication_graph(p, r);
    } else {
      for (int i = 0; i < n; ++i) x.push_back(side * unit(rng));
      g = md::communication_graph(x, r);
    }
    const auto d = md::distributed_spanning_tree(g, leader);
    const auto b = md::breadth_first_tree(g, leader);
    SCOPED_TRACE("case " + std::to_string(c) + ", n = " + std::to_string(n) +
                 ", leader = " + std::to_string(leader));
    ASSERT_EQ(d.parent, b.parent);
    ASSERT_EQ(d.hop, b.hop);
    ASSERT_EQ(d.unreached, b.unreached);
    ASSERT_EQ(d.rounds, md::tree_depth(d) + 1);
    if (md::tree_depth(d) >= 5) ++deep;
    // Every reached agent's parent is a neighbour one hop closer.
    for (int i = 0; i < n; ++i)
      if (i != leader && d.hop[i] >= 0) {
        ASSERT_TRUE(g.adjacent(i, d.parent[i]));
        ASSERT_EQ(d.hop[d.parent[i]] + 1, d.hop[i]);
      }
    if (d.unreached.empty()) {
      ++connected;
      if (planar)
        ASSERT_NO_THROW(md::validate_tree(d.parent, leader, p, r));
      else
        ASSERT_NO_THROW(md::validate_tree(d.parent, leader, x, r));
      ASSERT_NO_THROW(md::validate_tree(d.parent, leader, g));
    } else {
      ++disconnected;
      expect_contains(error_of([&] { md::validate_tree(d.parent, leader, g); }),
                      {"agent " + std::to_string(d.unreached.front()), "no parent"});
    }
  }
  RecordProperty("connected", connected);
  RecordProperty("disconnected", disconnected);
  RecordProperty("depth_at_least_5", deep);
  std::cout << "[ info ] " << cases << " cases: " << connected << " connected, " << disconnected
            << " disconnected, " << deep << " with depth >= 5\n";
  if (cases >= 200) {  // the generator must cover both kinds and non-trivial depths
    EXPECT_GE(connected, cases / 10);
    EXPECT_GE(disconnected, cases / 10);
    EXPECT_GE(deep, cases / 20);
  }
}

TEST(ValidateTree, AcceptsAValidTree) {
  const std::vector<double> x{0.0, 1.0, 2.0, -1.0};
  EXPECT_NO_THROW(md::validate_tree({-1, 0, 1, 0}, 0, x, 1.0));
  EXPECT_NO_THROW(md::validate_tree({1, -1, 1, 0}, 1, x, 1.0));
}

TEST(ValidateTree, ErrorsNameTheAgents) {
  const std::vector<double> x{0.0, 1.0, 2.0, 3.0, 4.0};
  const double r = 1.5;
  // Parent outside communication range: agent 3 -> 0 is 3 m apart.
  expect_contains(error_of([&] { md::validate_tree({-1, 0, 1, 0, 3}, 0, x, r); }),
                  {"agent 3", "parent 0", "3 m apart", "r = 1.5"});
  // Cycle 2 -> 3 -> 4 -> 2, not reaching leader 0; agent 1 fine.
  expect_contains(error_of([&] { md::validate_tree({-1, 0, 3, 4, 2}, 0, x, r); }),
                  {"agents 2 -> 3 -> 4 -> 2", "cycle", "leader 0"});
  // Chain into a cycle: agent 2 -> 3 -> 4 -> 3.
  expect_contains(error_of([&] { md::validate_tree({-1, 0, 3, 4, 3}, 0, x, r); }),
                  {"agents 3 -> 4 -> 3", "cycle", "agent 2's chain"});
  // Own parent.
  expect_contains(error_of([&] { md::validate_tree({-1, 0, 2, 2, 3}, 0, x, r); }),
                  {"agent 2", "own parent"});
  // Agent without a parent: its chain does not reach the leader.
  expect_contains(error_of([&] { md::validate_tree({-1, 0, -1, 2, 3}, 0, x, r); }),
                  {"agent 2", "no parent", "leader 0"});
  // Leader with a parent: not rooted at the leader.
  expect_contains(error_of([&] { md::validate_tree({1, 0, 1, 2, 3}, 0, x, r); }),
                  {"leader 0", "parent 1", "rooted"});
  // Parent index out of range.
  expect_contains(error_of([&] { md::validate_tree({-1, 0, 9, 2, 3}, 0, x, r); }),
                  {"agent 2", "parent index 9", "[0, 5)"});
  expect_contains(error_of([&] { md::validate_tree({-1, 0, -4, 2, 3}, 0, x, r); }),
                  {"agent 2", "parent index -4"});
  // Leader out of range, size mismatch, bad radius.
  expect_contains(error_of([&] { md::validate_tree({-1, 0, 1, 2, 3}, 5, x, r); }), {"leader 5"});
  expect_contains(error_of([&] { md::validate_tree({-1, 0}, 0, x, r); }), {"2 parents", "5 agents"});
  expect_contains(error_of([&] { md::validate_tree({-1, 0, 1, 2, 3}, 0, x, -1.0); }), {"radius"});
}

TEST(ValidateTree, TwoDimensionalAndGraphRange) {
  const std::vector<Eigen::Vector2d> p{{0, 0}, {1, 1}, {2, 0}};
  // 1 -> 0 is sqrt(2) <= 1.5; 2 -> 0 is 2 > 1.5; 2 -> 1 is sqrt(2).
  EXPECT_NO_THROW(md::validate_tree({-1, 0, 1}, 0, p, 1.5));
  expect_contains(error_of([&] { md::validate_tree({-1, 0, 0}, 0, p, 1.5); }),
                  {"agent 2", "parent 0", "2 m apart"});
  const auto g = md::communication_graph(p, 1.5);
  EXPECT_NO_THROW(md::validate_tree({-1, 0, 1}, 0, g));
  expect_contains(error_of([&] { md::validate_tree({-1, 0, 0}, 0, g); }),
                  {"agent 2", "parent 0", "not adjacent"});
}
