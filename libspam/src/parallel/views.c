/* The simulation's objects for the files that work on them without seeing the simulation (_p_SpamSim): the
   particles and their decomposition, the model, the RHS's stage, the Verlet lists. A file that takes these sees
   nothing of the run (monitors, outputs, checkpoints), and writes only what it is handed. */
#include <spam/impl/simimpl.h>

SpamParticles *SpamSimParticles(SpamSim sim)
{
  return &sim->particles;
}

SpamModel *SpamSimModel(SpamSim sim)
{
  return &sim->model;
}

SpamStage *SpamSimStage(SpamSim sim)
{
  return &sim->stage;
}

SpamLists *SpamSimLists(SpamSim sim)
{
  return &sim->lists;
}

SpamObservers *SpamSimObservers(SpamSim sim)
{
  return &sim->obs;
}

SpamMonitoring *SpamSimMonitoring(SpamSim sim)
{
  return &sim->mon;
}

SpamScene *SpamSimScene(SpamSim sim)
{
  return &sim->scene;
}

SpamLyapunov SpamSimLyapunov(SpamSim sim)
{
  return sim->lyap;
}

/* The second run in lockstep (-spam_twin), or NULL. */
SpamSim SpamSimTwin(SpamSim sim)
{
  return sim->twin;
}

/* -spam_name */
const char *SpamSimRunName(SpamSim sim)
{
  return sim->run_name;
}

PetscBool SpamSimIsSetUp(SpamSim sim)
{
  return sim->setupcalled;
}
