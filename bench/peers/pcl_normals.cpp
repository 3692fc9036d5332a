// Peer for bench/normals_vs_peers.sh: PCL's NormalEstimationOMP on a PLY file.
//   pcl_normals FILE.ply knn K THREADS | pcl_normals FILE.ply radius R THREADS
// Prints "points seconds_total seconds_load" (load + k-d tree + normals, in process).
// Built by the script against libpcl-dev, never by Lucent's own build.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <pcl/features/normal_3d_omp.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

int main(int argc, char** argv) {
    if (argc != 5) {
        std::fprintf(stderr, "usage: %s FILE.ply knn|radius VALUE THREADS\n", argv[0]);
        return 2;
    }
    const std::string mode = argv[2];
    const double value = std::atof(argv[3]);
    const int threads = std::atoi(argv[4]);
    const auto start = std::chrono::steady_clock::now();
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    if (pcl::io::loadPLYFile(argv[1], *cloud) < 0) {
        std::fprintf(stderr, "%s: cannot read\n", argv[1]);
        return 1;
    }
    const auto loaded = std::chrono::steady_clock::now();
    pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> estimation(threads);
    estimation.setInputCloud(cloud);
    estimation.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
    if (mode == "knn") estimation.setKSearch(int(value));
    else estimation.setRadiusSearch(value);
    pcl::PointCloud<pcl::Normal> normals;
    estimation.compute(normals);
    const auto done = std::chrono::steady_clock::now();
    std::printf("%zu %.3f %.3f\n", cloud->size(), std::chrono::duration<double>(done - start).count(),
                std::chrono::duration<double>(loaded - start).count());
    return 0;
}
