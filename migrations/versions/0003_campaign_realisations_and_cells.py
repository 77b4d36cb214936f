"""Seakeeping campaigns: one row per realisation (unique per job, cell, index) and one per cell summary.

Revision ID: 0003
Revises: 0002
Create Date: 2026-12-14 17:59:12.775536
"""
from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = '0003'
down_revision = '0002'
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.create_table('campaign_cells',
    sa.Column('job_id', sa.String(length=32), nullable=False),
    sa.Column('cell_index', sa.Integer(), nullable=False),
    sa.Column('kg_m', sa.Float(), nullable=False),
    sa.Column('hs_m', sa.Float(), nullable=False),
    sa.Column('tz_s', sa.Float(), nullable=False),
    sa.Column('heading_deg', sa.Float(), nullable=False),
    sa.Column('summary', sa.JSON(), nullable=False),
    sa.ForeignKeyConstraint(['job_id'], ['jobs.id'], name=op.f('fk_campaign_cells_job_id_jobs'), ondelete='CASCADE'),
    sa.PrimaryKeyConstraint('job_id', 'cell_index', name=op.f('pk_campaign_cells'))
    )
    op.create_table('campaign_realisations',
    sa.Column('job_id', sa.String(length=32), nullable=False),
    sa.Column('cell_index', sa.Integer(), nullable=False),
    sa.Column('realisation_index', sa.Integer(), nullable=False),
    sa.Column('seed', sa.JSON(), nullable=False),
    sa.Column('record', sa.JSON(), nullable=False),
    sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    sa.ForeignKeyConstraint(['job_id'], ['jobs.id'], name=op.f('fk_campaign_realisations_job_id_jobs'),
                            ondelete='CASCADE'),
    sa.PrimaryKeyConstraint('job_id', 'cell_index', 'realisation_index', name=op.f('pk_campaign_realisations'))
    )


def downgrade() -> None:
    op.drop_table('campaign_realisations')
    op.drop_table('campaign_cells')
