"""Transit plans: the job kind 'transit_plan' and one row per departure of a plan.

Revision ID: 0006
Revises: 0005
Create Date: 2026-12-22 09:30:00.000000
"""
from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = '0006'
down_revision = '0005'
branch_labels = None
depends_on = None

OLD_KINDS = "kind IN ('squat_study', 'seakeeping_campaign')"
NEW_KINDS = "kind IN ('squat_study', 'seakeeping_campaign', 'transit_plan')"


def _kinds(rule: str) -> None:
    # batch mode: SQLite rebuilds the table (a CHECK cannot be altered in place), PostgreSQL alters it
    with op.batch_alter_table('jobs') as batch:
        batch.drop_constraint(op.f('ck_jobs_kind'), type_='check')
        batch.create_check_constraint(op.f('ck_jobs_kind'), rule)


def upgrade() -> None:
    _kinds(NEW_KINDS)
    op.create_table('transit_departures',
    sa.Column('job_id', sa.String(length=32), nullable=False),
    sa.Column('departure_index', sa.Integer(), nullable=False),
    sa.Column('go', sa.Boolean(), nullable=False),
    sa.Column('payload', sa.JSON(), nullable=False),
    sa.ForeignKeyConstraint(['job_id'], ['jobs.id'], name=op.f('fk_transit_departures_job_id_jobs'),
                            ondelete='CASCADE'),
    sa.PrimaryKeyConstraint('job_id', 'departure_index', name=op.f('pk_transit_departures'))
    )


def downgrade() -> None:
    op.drop_table('transit_departures')
    op.execute("DELETE FROM jobs WHERE kind = 'transit_plan'")
    _kinds(OLD_KINDS)
