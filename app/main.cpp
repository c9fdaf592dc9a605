#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "robot/robot_model.hpp"

int main(int argc, char** argv) {
  CLI::App app{"crawler: learn a gait for a URDF robot in Bullet with GA + importance sampling"};
  app.require_subcommand(1);
  crawler::app::addInspectCommand(app);
  crawler::app::addGaitCommand(app);
  crawler::app::addTrainCommand(app);
  crawler::app::addExperimentCommand(app);
  crawler::app::addRenderCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const crawler::robot::UrdfError& e) {
    std::fprintf(stderr, "crawler: error: %s\n", e.what());
    return 2;
  } catch (const crawler::app::InputError& e) {
    std::fprintf(stderr, "crawler: error: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "crawler: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "crawler: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
