//! A world with obstacles: they sit in the scene every sensor looks at (a
//! sonar's ping sees their faces); no pilot reads them.

use std::sync::Arc;

use crate::model::Dynamics;
use crate::obstacle::Obstacles;

use super::world::World;

impl<D: Dynamics> World<D> {
    /// The same world with these obstacles in it.
    pub fn with_obstacles(mut self, obstacles: Obstacles) -> World<D> {
        self.obstacles = (!obstacles.is_empty()).then(|| Arc::new(obstacles));
        self
    }

    /// The world's obstacles, if it has any.
    pub fn obstacles(&self) -> Option<&Obstacles> {
        self.obstacles.as_deref()
    }

    /// A shared handle on them (for an observer that measures clearances).
    pub fn obstacles_shared(&self) -> Option<Arc<Obstacles>> {
        self.obstacles.clone()
    }
}
