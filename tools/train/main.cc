// lcplan-train: the learned controller's offline pipeline.
//   lcplan-train datagen --system first_order|second_order -o data.lcd [--json]
//   lcplan-train train --data data.lcd -o model.lcm [--json]
//   lcplan-train eval --model model.lcm [--data data.lcd] [--json] [--png-dir DIR]
//   lcplan-train robot --robot FILE|--system SYSTEM [--json]
#include <CLI/CLI.hpp>
#include <string>

#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"lcplan-train: datagen, train and eval of the learned controller"};
  app.require_subcommand(1);
  lcplan::train::DatagenArgs datagen;
  lcplan::train::AddDatagenCommand(app, datagen);
  lcplan::train::TrainArgs train;
  lcplan::train::AddTrainCommand(app, train);
  lcplan::train::EvalArgs eval;
  lcplan::train::AddEvalCommand(app, eval);
  lcplan::train::RobotArgs robot;
  lcplan::train::AddRobotCommand(app, robot);
  CLI11_PARSE(app, argc, argv);
  if (app.got_subcommand("datagen")) return lcplan::train::RunDatagen(datagen);
  if (app.got_subcommand("robot")) return lcplan::train::RunRobot(robot);
  std::string command_line = "lcplan-train";
  for (int i = 1; i < argc; ++i) command_line += std::string(" ") + argv[i];
  if (app.got_subcommand("train")) return lcplan::train::RunTrain(train, command_line);
  if (app.got_subcommand("eval")) return lcplan::train::RunEval(eval);
  return 2;
}
